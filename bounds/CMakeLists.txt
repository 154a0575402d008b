# Pure-math bounds for the many-light integrators: geometric terms per light type and material terms per lobe.
# Header-only math from host/core (vecmath.h) is the only host code it sees.
add_library(lc_bounds STATIC geometric_bounds.cpp material_bounds.cpp visibility_bounds.cpp)
target_link_libraries(lc_bounds PUBLIC lc_options)
