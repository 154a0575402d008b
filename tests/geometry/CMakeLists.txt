lc_add_test(test_geometry lc_accel
  test_triangle_mesh.cpp
  test_quadrics.cpp
  test_scene_geometry.cpp
  test_mesh_inputs.cpp
  test_ply_reader.cpp
  test_shape_factory.cpp
  test_alpha.cpp)
