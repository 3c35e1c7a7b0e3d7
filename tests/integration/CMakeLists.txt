# Integration tests: the real longjump-master and longjump-worker binaries, real processes and
# real sockets, everything on 127.0.0.1. Each TEST is its own ctest test (label `integration`), so
# `ctest -L integration -j2` runs them in parallel; every wait inside them is bounded.
add_library(longjump_integration_support STATIC process.cpp harness.cpp)
target_include_directories(longjump_integration_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_integration_support PUBLIC GTest::gtest)
target_compile_definitions(longjump_integration_support
  PUBLIC LONGJUMP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
longjump_target_warnings(longjump_integration_support)

foreach(name determinism resume resume_if_present bad_input faults)
  longjump_test(test_integration_${name} LABEL integration
    SOURCES test_${name}.cpp
    LIBS longjump_integration_support longjump_common)
  add_dependencies(test_integration_${name} longjump-master longjump-worker)
endforeach()

longjump_test(test_integration_failures LABEL integration SOURCES test_failures.cpp
  LIBS longjump_integration_support longjump_common nlohmann_json::nlohmann_json)
add_dependencies(test_integration_failures longjump-master longjump-worker)
