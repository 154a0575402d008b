# The base layer: vectors, colours, RNG and sampling tables, which bounds/, integrator/ and host/ all use.
# It depends on nothing.
add_library(lc_base STATIC sampling.cpp)
target_link_libraries(lc_base PUBLIC lc_options)
lc_layer_include(lc_base base)
