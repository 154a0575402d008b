# The numerical stress suite (docs/robustness.md): every test carries the CTest label `stress` and a timeout,
# so a hang fails instead of blocking CI.
set(LC_STRESS_TIMEOUT 120)

function(lc_add_stress_test name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  lc_layer_include(${name} tests)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS stress TIMEOUT ${LC_STRESS_TIMEOUT})
endfunction()

lc_add_stress_test(test_stress_cuts lc_integrator test_stress_cuts.cpp)
lc_add_stress_test(test_stress_scenes lc_render test_stress_geometry.cpp test_stress_lights.cpp)
