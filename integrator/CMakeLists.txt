# The many-light integrator module: VPLs, light trees, cuts and their settings. Sees bounds/ and base/ only;
# renderers reach it through many_light_host.h.
add_library(lc_integrator STATIC vpl_generator.cpp light_tree.cpp light_tree_instants.cpp lightcut.cpp cut.cpp
            cut_observed.cpp driver.cpp gather_tree.cpp product_cut.cpp mdlc_integrator.cpp
            column_clustering.cpp mrcs_integrator.cpp near_lights.cpp)
target_link_libraries(lc_integrator PUBLIC lc_bounds TBB::tbb)
lc_layer_include(lc_integrator integrator)
# The cut's inner loop (bounds/fast_bounds.h) takes square roots of values it knows are >= 0: without errno
# handling the compiler can vectorize them.
target_compile_options(lc_integrator PRIVATE -fno-math-errno)
