# lc_scene: the scene and its loader (pbrt-v4's graphics state, each object made as its directive arrives).
add_library(lc_scene STATIC scene.cpp scene_loader.cpp)
target_link_libraries(lc_scene PUBLIC lc_cameras lc_samplers lc_film lc_media lc_materials lc_lights lc_accel)
