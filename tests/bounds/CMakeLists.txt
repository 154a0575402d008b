# The bounds library alone: edge cases and the bound-tightness tests (10^6 configurations per family).
lc_add_test(test_bounds lc_bounds test_geometric_edge_cases.cpp test_material_edge_cases.cpp tightness_harness.cpp
            test_fast_bounds.cpp
            test_tightness.cpp)
target_link_libraries(test_bounds PRIVATE Threads::Threads)
# The host's lobe descriptions (describeLobes) against the host BxDFs (the BxDF list of tests/materials).
lc_add_test(test_bounds_host lc_materials test_host_lobes.cpp ../materials/bxdf_cases.cpp)
