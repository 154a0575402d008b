lc_add_test(test_render lc_render test_furnace.cpp test_determinism.cpp test_cornell_box.cpp
            test_scene_loader.cpp test_camera_sampler.cpp test_lightcuts_vs_vpl.cpp test_convergence.cpp
            test_alpha_scenes.cpp test_normal_map.cpp test_diffuse_fast_path.cpp test_occluder_patches.cpp
            test_vpl_convergence.cpp test_settings_reader.cpp
            test_gather_scopes.cpp test_mdlc_render.cpp test_mrcs_render.cpp)
