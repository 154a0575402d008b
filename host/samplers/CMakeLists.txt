add_library(lc_samplers STATIC sampler.cpp)
target_link_libraries(lc_samplers PUBLIC lc_parser)
