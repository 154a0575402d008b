add_library(lc_materials STATIC
  bxdfs.cpp
  dielectric_bxdf.cpp
  coat_tables.cpp
  coated.cpp
  coated_bxdfs.cpp
  material_params.cpp
  materials.cpp
  describe_lobes.cpp
  normal_map.cpp)
target_link_libraries(lc_materials PUBLIC lc_textures lc_bounds)
