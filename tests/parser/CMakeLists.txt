lc_add_test(test_parser lc_parser test_directives.cpp test_files.cpp test_params.cpp test_spectra.cpp
            test_scenes.cpp)
target_link_libraries(test_parser PRIVATE ZLIB::ZLIB)  # the tests write .gz files
# Fuzz regressions: the fuzz harness sources (fuzz/) compiled into a normal test; see fuzz/README.md.
lc_add_test(test_fuzz_regressions lc_render test_fuzz_regressions.cpp ${PROJECT_SOURCE_DIR}/fuzz/parse_harness.cpp
            ${PROJECT_SOURCE_DIR}/fuzz/scene_harness.cpp ${PROJECT_SOURCE_DIR}/fuzz/ply_harness.cpp)
lc_layer_include(test_fuzz_regressions fuzz)
