# The many-light integrator module: VPLs, light trees, cuts. Depends on bounds/ and on the host's header-only
# math, RNG/sampling (lc_core) and tracked parameters (lc_parser) only; renderers reach it through
# many_light_host.h.
add_library(lc_integrator STATIC vpl_generator.cpp light_tree.cpp lightcut.cpp)
target_link_libraries(lc_integrator PUBLIC lc_bounds lc_parser lc_core TBB::tbb)
# The cut's inner loop (bounds/fast_bounds.h) takes square roots of values it knows are >= 0: without errno
# handling the compiler can vectorize them.
target_compile_options(lc_integrator PRIVATE -fno-math-errno)
