include(GoogleTest)

# A GoogleTest program registered test by test, labelled so that presets can pick suites:
# `unit` (fast, pure), `integration` (real processes and sockets), `long` (soak, quality, chaos).
function(longjump_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  longjump_target_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(quality)
add_subdirectory(integration)
add_subdirectory(simulate)
add_subdirectory(landing)
