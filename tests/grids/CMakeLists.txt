lc_add_test(test_density_grid lc_grid test_density_grid.cpp)
target_link_libraries(test_density_grid PRIVATE OpenVDB::openvdb)
target_include_directories(test_density_grid SYSTEM PRIVATE ${NANOVDB_INCLUDE_DIR})
set_source_files_properties(test_density_grid.cpp PROPERTIES COMPILE_OPTIONS "${LC_OPENVDB_SANITIZE_FLAGS}")
