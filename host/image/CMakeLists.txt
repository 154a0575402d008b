# lc_image: image files (OpenImageIO) and display transforms (OpenColorIO).
add_library(lc_image STATIC image_io.cpp)
target_link_libraries(lc_image PUBLIC lc_core lc_parser PRIVATE PkgConfig::OIIO PkgConfig::OCIO)

# The shipped OCIO config; defaultOcioConfigPath() looks for it at <prefix>/share/lightcuts/ocio/.
install(FILES ${PROJECT_SOURCE_DIR}/ocio/config.ocio DESTINATION share/lightcuts/ocio)
