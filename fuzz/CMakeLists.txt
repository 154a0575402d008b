# libFuzzer targets (clang only), built when LC_FUZZ is ON; scripts/fuzz.sh configures, builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LC_FUZZ needs clang for libFuzzer, e.g. -DCMAKE_CXX_COMPILER=clang++-14 "
                      "(Debian 12: apt-get install clang-14 libclang-rt-14-dev)")
endif()

# Every project library links lc_options, so this instruments lc_core, lc_parser, lc_render and what they use
# for coverage feedback and the sanitizers, and leaves third-party code alone. Only in a LC_FUZZ build.
target_compile_options(lc_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                                            -fno-sanitize-recover=undefined)
target_link_options(lc_options INTERFACE -fsanitize=address,undefined)

# lc_add_fuzzer(NAME LIBRARY source...): a libFuzzer executable (libFuzzer provides main).
function(lc_add_fuzzer name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library})
  lc_layer_include(${name} fuzz)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

lc_add_fuzzer(fuzz_scene_parser lc_parser fuzz_scene_parser.cpp parse_harness.cpp)
lc_add_fuzzer(fuzz_scene_loader lc_render fuzz_scene_loader.cpp scene_harness.cpp parse_harness.cpp)
lc_add_fuzzer(fuzz_ply_reader lc_accel fuzz_ply_reader.cpp ply_harness.cpp)
