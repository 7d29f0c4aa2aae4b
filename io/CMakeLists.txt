# Reading and writing trusses (the JSON truss format), facilities (the facility file) and plans
# (the plan file), output files, and text views of a structure.
add_library(trussplan_io src/errors.cpp src/atomic_write.cpp src/json_reading.cpp src/truss_file.cpp
                         src/grid_drawing.cpp src/summary.cpp src/plan_writer.cpp
                         src/plan_reader.cpp src/plan_check.cpp src/facility_file.cpp
                         src/state_file.cpp src/charts.cpp src/drawings.cpp
                         src/label_placement.cpp src/text_format.cpp)
add_library(trussplan::io ALIAS trussplan_io)
target_include_directories(trussplan_io PUBLIC include)
# summary.hpp hands out nlohmann::json so that later outputs can embed the summary.
target_link_libraries(trussplan_io PUBLIC trussplan::core trussplan::search trussplan::costs
                                           nlohmann_json::nlohmann_json PRIVATE fmt::fmt
                                           PkgConfig::CAIRO)
