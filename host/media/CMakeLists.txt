add_library(lc_media STATIC medium.cpp)
target_link_libraries(lc_media PUBLIC lc_parser)
