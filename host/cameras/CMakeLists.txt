add_library(lc_cameras STATIC camera.cpp)
target_link_libraries(lc_cameras PUBLIC lc_accel lc_lights)
