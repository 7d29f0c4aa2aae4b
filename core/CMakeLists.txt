# The truss model: cells, nodes, struts, units, pieces, the immutable Structure and generators.
add_library(trussplan_core src/cell.cpp src/structure.cpp src/generators.cpp src/symmetry.cpp)
add_library(trussplan::core ALIAS trussplan_core)
target_include_directories(trussplan_core PUBLIC include)
