# The cost model: the facility (its values and their checks; io reads and writes facility files),
# the five cost terms of docs/model.md section 7 (rotation, translation, time, energy,
# stability by linear truss analysis: a block LDL' of its own, CHOLMOD's as the reference and for
# the AMD order) and cost expressions.
add_library(trussplan_costs src/cost_term.cpp src/cost_expression.cpp src/facility.cpp
                            src/cost_model.cpp src/truss_solver.cpp src/cholmod_truss_solver.cpp)
add_library(trussplan::costs ALIAS trussplan_costs)
target_include_directories(trussplan_costs PUBLIC include)
# CHOLMOD stays in the sources: the public headers do not name it.
target_link_libraries(trussplan_costs PUBLIC trussplan::core
                                      PRIVATE Eigen3::Eigen SuiteSparse::CHOLMOD)
