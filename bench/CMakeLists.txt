# C++ benchmarks (the Python ones drive lcrender): built with the project, run by hand (bench/README.md).
add_executable(lc_shadow_queries shadow_queries.cpp)
target_link_libraries(lc_shadow_queries PRIVATE lc_render)
lc_layer_include(lc_shadow_queries bench)
