# Everything above the per-area libraries: scene loading, cameras, samplers, film, media, integrators and the
# render loop. Sources of several host/ folders, listed explicitly.
add_library(lc_render STATIC
  ../scene/scene.cpp
  ../scene/scene_loader.cpp
  ../cameras/camera.cpp
  ../samplers/sampler.cpp
  ../film/film.cpp
  ../media/medium.cpp
  ../integrators/registry.cpp
  ../integrators/path/path_tracer.cpp
  ../integrators/path/diffuse_fast_path.cpp
  ../integrators/many_lights/host_adapter.cpp
  ../integrators/many_lights/occluder_patches.cpp
  progress.cpp
  render_loop.cpp
  render_job.cpp)
target_link_libraries(lc_render PUBLIC lc_materials lc_geometry lc_lights lc_image lc_integrator)
