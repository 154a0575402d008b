# lc_shapes: shapes. CGAL is confined to loop_subdivision.cpp; PLY files are read by the project's own reader
# (ply_reader.cpp); the parameter-reading factory is shape_factory.cpp.
add_library(lc_shapes STATIC
  shape.cpp
  shape_factory.cpp
  triangle_mesh.cpp
  quadric.cpp
  sphere.cpp
  disk.cpp
  bilinear_patch.cpp
  loop_subdivision.cpp
  ply_reader.cpp
  ply_mesh.cpp)
target_link_libraries(lc_shapes PUBLIC lc_parser PRIVATE CGAL::CGAL)
