lc_add_test(test_image lc_film test_image_io.cpp test_filter.cpp test_create_filter.cpp)
# The tests write a few raw files (gray, 16-bit, PFM) and inspect EXR channel formats directly.
target_link_libraries(test_image PRIVATE PkgConfig::OIIO)
