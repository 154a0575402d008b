lc_add_test(test_integrator lc_integrator test_light_tree.cpp test_lightcut.cpp test_settings.cpp test_mdlc.cpp
            test_mrcs.cpp)
