# The bundled pbrt-v4-compatible host renderer, one static library per area so each builds and tests alone.
# Dependencies point one way: core <- parser <- image <- materials/geometry/lights <- render.

add_library(lc_core STATIC core/error.cpp core/stats.cpp core/transform.cpp)
target_link_libraries(lc_core PUBLIC lc_base Threads::Threads)
lc_layer_include(lc_core host)

add_subdirectory(parser)     # lc_parser: tokenizer, parser, tracked parameters, spectra
add_subdirectory(image)      # lc_image: OpenImageIO files, OpenColorIO display transforms
add_subdirectory(materials)  # lc_materials: BSDFs, materials and textures (textures/ sources too)
add_subdirectory(shapes)     # lc_geometry: shapes and Embree scene geometry (accel/ sources too)
add_subdirectory(lights)     # lc_lights: point, spot, distant, infinite, diffuse area
add_subdirectory(render)     # lc_render: scene builder, cameras, samplers, film, media, integrators, CLI

# lc_grid: density grids from OpenVDB (.vdb) and NanoVDB (.nvdb) files, for the grid media to come; lcrender links
# it once a medium uses it (OpenVDB is a large shared library to load at startup).
add_library(lc_grid STATIC media/density_grid.cpp)
target_link_libraries(lc_grid PUBLIC lc_core PRIVATE OpenVDB::openvdb)
target_include_directories(lc_grid SYSTEM PRIVATE ${NANOVDB_INCLUDE_DIR})
set_source_files_properties(media/density_grid.cpp PROPERTIES COMPILE_OPTIONS "${LC_OPENVDB_SANITIZE_FLAGS}")

add_executable(lcrender app/lcrender.cpp)
target_link_libraries(lcrender PRIVATE lc_render)
