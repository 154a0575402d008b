# lc_accel: the shapes on one Embree scene (instances, motion, alpha cutouts).
add_library(lc_accel STATIC scene_geometry.cpp)
target_link_libraries(lc_accel PUBLIC lc_shapes lc_textures embree)
