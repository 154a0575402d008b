# lc_grid: density grids from OpenVDB (.vdb) and NanoVDB (.nvdb) files, for the grid media to come; lcrender links
# it once a medium uses it (OpenVDB is a large shared library to load at startup).
add_library(lc_grid STATIC density_grid.cpp)
target_link_libraries(lc_grid PUBLIC lc_core PRIVATE OpenVDB::openvdb)
target_include_directories(lc_grid SYSTEM PRIVATE ${NANOVDB_INCLUDE_DIR})
set_source_files_properties(density_grid.cpp PROPERTIES COMPILE_OPTIONS "${LC_OPENVDB_SANITIZE_FLAGS}")
