# Production rules as precomputed masks, packed states, and the engines over the state graph.
add_library(trussplan_search src/rules.cpp src/budget.cpp src/enumerate.cpp src/state_graph.cpp
                             src/reference_rules.cpp src/planner.cpp src/repair.cpp
                             src/pareto.cpp src/score.cpp src/advisor.cpp)
add_library(trussplan::search ALIAS trussplan_search)
target_include_directories(trussplan_search PUBLIC include PRIVATE src)
target_link_libraries(trussplan_search PUBLIC trussplan::core trussplan::costs Boost::headers
                                        PRIVATE Threads::Threads)
