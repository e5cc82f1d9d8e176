# Accuracy regressions on the bundled simulated scenario (slower than unit tests: minutes).
if(TARGET canyon_sim)
  add_executable(canyon_accuracy_tests bundled_scenario_test.cpp robust_models_test.cpp adaptive_window_test.cpp)
  target_link_libraries(canyon_accuracy_tests PRIVATE canyon::evaluation canyon_sim GTest::gtest GTest::gtest_main)
  target_compile_definitions(canyon_accuracy_tests PRIVATE CANYON_CONFIG_DIR="${CANYON_SOURCE_DIR}/config")
  gtest_discover_tests(canyon_accuracy_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS accuracy TIMEOUT 1200)
endif()
