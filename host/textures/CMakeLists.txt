add_library(lc_textures STATIC textures.cpp image_texture.cpp)
target_link_libraries(lc_textures PUBLIC lc_image lc_parser)
