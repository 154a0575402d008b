# lc_integrators: the registry, the path tracers, the many-light module's adapter (many_lights/) and the pixel
# loops they share (pixel_loop.cpp).
add_library(lc_integrators STATIC
  registry.cpp
  pixel_loop.cpp
  path/path_tracer.cpp
  path/diffuse_fast_path.cpp
  many_lights/host_adapter.cpp
  many_lights/occluder_patches.cpp)
target_link_libraries(lc_integrators PUBLIC lc_scene lc_integrator)
