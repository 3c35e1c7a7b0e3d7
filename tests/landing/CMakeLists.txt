# The coupled body-sand evaluation at full size: seconds per case, so not `unit`. The random
# genome comparison of floating window and full pit takes minutes: label `long`.
add_executable(test_landing test_landing.cpp)
target_link_libraries(test_landing PRIVATE longjump_sim GTest::gtest GTest::gtest_main)
longjump_target_warnings(test_landing)
gtest_discover_tests(test_landing TEST_FILTER "Landing.*" PROPERTIES LABELS simulation
  DISCOVERY_TIMEOUT 60 TEST_LIST landing_tests)
gtest_discover_tests(test_landing TEST_FILTER "LandingLong.*" PROPERTIES LABELS long
  DISCOVERY_TIMEOUT 60 TEST_LIST landing_long_tests)

longjump_test(test_quick_run LABEL integration SOURCES test_quick_run.cpp LIBS)
target_compile_definitions(test_quick_run PRIVATE LONGJUMP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_quick_run longjump-master longjump-worker)

add_executable(test_drag test_drag.cpp)
target_link_libraries(test_drag PRIVATE longjump_sim GTest::gtest GTest::gtest_main)
longjump_target_warnings(test_drag)
gtest_discover_tests(test_drag PROPERTIES LABELS simulation DISCOVERY_TIMEOUT 60)
