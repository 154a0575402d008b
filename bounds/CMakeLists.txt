# Pure-math bounds for the many-light integrators: geometric terms per light type and material terms per lobe.
# Sees the base layer only.
add_library(lc_bounds STATIC geometric_bounds.cpp material_bounds.cpp visibility_bounds.cpp cube_map_bounds.cpp)
target_link_libraries(lc_bounds PUBLIC lc_base)
lc_layer_include(lc_bounds bounds)
