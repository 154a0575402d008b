# Cuts checked node by node against exact sums, and culled clusters against rays (cut_checker.h): on the mock
# host's glossy and diffuse surfaces, and over the VPL trees of real scenes.
lc_add_test(test_cuts lc_integrator test_cut_nodes_mock.cpp)
lc_add_test(test_cuts_scenes lc_render test_cut_nodes_scenes.cpp ../materials/bxdf_cases.cpp)
