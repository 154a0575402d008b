# The bounds library alone: edge cases and the bound-tightness tests (10^6 configurations per family).
lc_add_test(test_bounds lc_bounds test_geometric_edge_cases.cpp test_material_edge_cases.cpp tightness_harness.cpp
            tightness_configs.cpp test_true_maximum.cpp
            test_fast_bounds.cpp
            test_tightness.cpp test_visibility_bounds.cpp test_cube_map_bounds.cpp)
target_link_libraries(test_bounds PRIVATE Threads::Threads)
# The host's lobe descriptions (describeLobes) against the host BxDFs (the BxDF list of tests/materials).
lc_add_test(test_bounds_host lc_materials test_host_lobes.cpp ../materials/bxdf_cases.cpp tightness_harness.cpp
            tightness_configs.cpp)
# The same fast-bound tests with the portable lanes of bounds/simd4.h (what CPUs without SSE2 run): the bounds
# library compiled again with LC_SIMD_PORTABLE, so no code of the SSE2 build is mixed in.
lc_add_test(test_fast_bounds_portable lc_base test_fast_bounds.cpp ${PROJECT_SOURCE_DIR}/bounds/geometric_bounds.cpp
            ${PROJECT_SOURCE_DIR}/bounds/material_bounds.cpp)
target_compile_definitions(test_fast_bounds_portable PRIVATE LC_SIMD_PORTABLE)
lc_layer_include(test_fast_bounds_portable bounds)
# CGAL as the exact oracle of the pair bounds' Minkowski sums (docs/mdlc.md): boxes through Nef polyhedra, hulls and
# 14-DOPs through exact polytope distances and quadratic programs.
lc_add_test(test_minkowski_cgal lc_bounds test_minkowski_cgal.cpp)
target_link_libraries(test_minkowski_cgal PRIVATE CGAL::CGAL)
