find_package(GTest REQUIRED)
include(GoogleTest)

# lc_add_test(NAME LIBRARY source...): one GoogleTest executable linked to LIBRARY, its tests registered
# with CTest (run from the source root so tests find scenes/ by relative path).
function(lc_add_test name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  lc_layer_include(${name} tests)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(parser)
add_subdirectory(image)
add_subdirectory(render)
add_subdirectory(cli)
add_subdirectory(lights)
add_subdirectory(geometry)
add_subdirectory(materials)
add_subdirectory(integrator)
add_subdirectory(bounds)
add_subdirectory(stress)
add_subdirectory(cuts)
add_subdirectory(grids)
add_subdirectory(port)

# The layers include only downward (tests/layers/check_layers.cmake).
add_test(NAME Layers.IncludesPointDown
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/tests/layers/check_layers.cmake)
