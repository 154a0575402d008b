# lc_film: the RGB film and the pixel filters (sampled by filter importance, pbrt-v4 8.8.1).
add_library(lc_film STATIC film.cpp filter.cpp)
target_link_libraries(lc_film PUBLIC lc_image lc_parser)
