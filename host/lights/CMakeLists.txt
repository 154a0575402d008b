add_library(lc_lights STATIC
  sphere_mapping.cpp
  point_light.cpp
  spot_light.cpp
  distant_light.cpp
  infinite_lights.cpp
  diffuse_area_light.cpp
  light_factory.cpp)
target_link_libraries(lc_lights PUBLIC lc_shapes lc_textures lc_image)
