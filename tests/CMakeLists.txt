include(GoogleTest)

# A GoogleTest program whose tests the caller registers (add_test), e.g. to order them as CTest
# fixtures.
function(longjump_test_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  longjump_target_warnings(${name})
endfunction()

# A GoogleTest program registered test by test, labelled so that presets can pick suites:
# `unit` (fast, pure), `integration` (real processes and sockets), `long` (soak, quality, chaos).
function(longjump_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  longjump_test_program(${name} SOURCES ${ARG_SOURCES} LIBS ${ARG_LIBS})
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

# A test of the simulation at full size, linked to the simulation library: suite `SUITE` runs in
# CI (label `simulation`), its full-strength variant `SUITELong` under label `long`.
function(longjump_simulation_test name)
  cmake_parse_arguments(ARG "" "SUITE" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE longjump_problems GTest::gtest GTest::gtest_main)
  longjump_target_warnings(${name})
  gtest_discover_tests(${name} TEST_FILTER "${ARG_SUITE}.*" PROPERTIES LABELS simulation
    DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_tests)
  gtest_discover_tests(${name} TEST_FILTER "${ARG_SUITE}Long.*" PROPERTIES LABELS long
    DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_long_tests)
endfunction()

add_subdirectory(support)
add_subdirectory(fuzz)
add_subdirectory(unit)
add_subdirectory(quality)
add_subdirectory(integration)
add_subdirectory(deploy)
add_subdirectory(simulate)
add_subdirectory(landing)
add_subdirectory(sand)
