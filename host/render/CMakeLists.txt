# lc_render: a render job: load a scene, render it with its integrator, write the image and the statistics.
add_library(lc_render STATIC render_job.cpp)
target_link_libraries(lc_render PUBLIC lc_integrators lc_image)
