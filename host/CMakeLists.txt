# The bundled pbrt-v4-compatible host renderer: one static library per folder, so each builds and is tested alone.
# Dependencies point one way (docs/design.md):
#   core <- parser <- image <- textures <- shapes <- accel, materials, lights <- cameras, samplers, film, media
#   <- scene <- integrators <- render <- app
add_subdirectory(core)         # lc_core: errors, transforms, interactions, run statistics, progress
add_subdirectory(parser)       # lc_parser: tokenizer, parser, tracked parameters, spectra
add_subdirectory(image)        # lc_image: OpenImageIO files, OpenColorIO display transforms
add_subdirectory(textures)     # lc_textures: float and spectrum textures, image textures
add_subdirectory(shapes)       # lc_shapes: shapes and their factory (our own PLY reader, CGAL for subdivision)
add_subdirectory(accel)        # lc_accel: the Embree scene of the shapes
add_subdirectory(materials)    # lc_materials: BSDFs, materials, their lobe descriptions for bounds/
add_subdirectory(lights)       # lc_lights: point, spot, distant, infinite, diffuse area
add_subdirectory(cameras)      # lc_cameras
add_subdirectory(samplers)     # lc_samplers
add_subdirectory(film)         # lc_film: the film and its pixel filters
add_subdirectory(media)        # lc_media: homogeneous media
add_subdirectory(grids)        # lc_grid: density grids from OpenVDB (.vdb) and NanoVDB (.nvdb), for grid media
add_subdirectory(scene)        # lc_scene: the scene and its loader
add_subdirectory(integrators)  # lc_integrators: registry, path/volpath, the many-light module's adapter, loops
add_subdirectory(render)       # lc_render: a render job (load, render, write)
add_subdirectory(app)          # lcrender
