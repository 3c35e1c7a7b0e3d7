# Integration tests: the real longjump-master and longjump-worker binaries, real processes and
# real sockets, everything on 127.0.0.1. Each TEST is its own ctest test (label `integration`), so
# `ctest -L integration -j2` runs them in parallel; every wait inside them is bounded.
add_library(longjump_integration_support STATIC process.cpp harness.cpp)
target_include_directories(longjump_integration_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_integration_support PUBLIC GTest::gtest longjump_master)
target_compile_definitions(longjump_integration_support
  PUBLIC LONGJUMP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
longjump_target_warnings(longjump_integration_support)

foreach(name determinism resume resume_if_present bad_input faults curve stragglers stalls
        disk_full checkpoint_cache serial_run)
  longjump_test(test_integration_${name} LABEL integration
    SOURCES test_${name}.cpp
    LIBS longjump_integration_support longjump_common)
  add_dependencies(test_integration_${name} longjump-master longjump-worker)
endforeach()

# Chaos (docs/reliability.md): workers and the master killed at random during a run. Suite Chaos
# runs in CI (label integration), ChaosLong (more generations, more kills) under label long.
longjump_test_program(test_integration_chaos SOURCES test_chaos.cpp
  LIBS longjump_integration_support longjump_common)
gtest_discover_tests(test_integration_chaos TEST_FILTER "Chaos.*" PROPERTIES LABELS integration
  DISCOVERY_TIMEOUT 60 TEST_LIST test_integration_chaos_tests)
gtest_discover_tests(test_integration_chaos TEST_FILTER "ChaosLong.*" PROPERTIES LABELS long
  DISCOVERY_TIMEOUT 60 TEST_LIST test_integration_chaos_long_tests)
add_dependencies(test_integration_chaos longjump-master longjump-worker)

# Master and workers in network namespaces of their own, joined by veth pairs: root and iproute2,
# else skipped saying why. A label of its own: about 35 s, and it changes the host's namespaces.
longjump_test(test_integration_partition LABEL partition SOURCES test_partition.cpp
  LIBS longjump_integration_support longjump_common)
add_dependencies(test_integration_partition longjump-master longjump-worker)

# The master under a flood of a million garbage messages.
longjump_test(test_integration_garbage_flood LABEL integration
  SOURCES test_garbage_flood.cpp garbage_mix.cpp
  LIBS longjump_integration_support longjump_common longjump_test_prometheus PkgConfig::HTTPLIB)
add_dependencies(test_integration_garbage_flood longjump-master longjump-worker)

longjump_test(test_integration_failures LABEL integration SOURCES test_failures.cpp
  LIBS longjump_integration_support longjump_common nlohmann_json::nlohmann_json)
add_dependencies(test_integration_failures longjump-master longjump-worker)

# Terminal progress: the master on a pseudo-terminal (forkpty, in glibc's libutil).
longjump_test(test_integration_terminal LABEL integration SOURCES test_terminal.cpp
  LIBS longjump_integration_support longjump_common util)
add_dependencies(test_integration_terminal longjump-master longjump-worker)

# Metrics and JSON logs (README "Metrics and logs"): scraped with cpp-httplib's client, the
# exposition read by tests/support's reader, the log lines by nlohmann_json.
foreach(name metrics json_logs)
  longjump_test(test_integration_${name} LABEL integration SOURCES test_${name}.cpp
    LIBS longjump_integration_support longjump_common longjump_test_prometheus
         nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
  add_dependencies(test_integration_${name} longjump-master longjump-worker)
endforeach()
# The image's healthcheck script, run from the source tree.
target_compile_definitions(test_integration_metrics PRIVATE
  LONGJUMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The report (README "The report"): one short real run, the CTest fixture the other two read.
# Registered by hand, not discovered, so that the fixture's order holds. The page is read back
# with libxml2 and the screenshot with libpng (deploy/install-deps.sh); Chromium renders it.
find_package(LibXml2 REQUIRED)
find_package(PNG REQUIRED)
longjump_test_program(test_integration_report SOURCES test_report.cpp
  LIBS longjump_integration_support nlohmann_json::nlohmann_json LibXml2::LibXml2 PNG::PNG)
set(report_run ${CMAKE_CURRENT_BINARY_DIR}/report-run)
target_compile_definitions(test_integration_report PRIVATE LONGJUMP_REPORT_RUN_DIR="${report_run}")
add_dependencies(test_integration_report longjump-master longjump-worker)
foreach(case ARunWritesALightReportDuringTheRunAndTheFullOneAtItsEnd
             CommandWritesEveryFigureAndTheSolutionsReproduceTheArchive
             HeadlessChromiumRendersEveryFigureAndTheScreenshotIsNotBlank
             AnInterruptedReportKillsItsSimulationsAndSaysSo
             AReportKilledOutrightLeavesNoSimulationRunning
             TheCommandIsRefusedOnTheDirectoryOfALiveRun
             ACompleteRunStartedAgainKeepsItsFullReport)
  add_test(NAME ReportTest.${case} COMMAND test_integration_report --gtest_filter=ReportTest.${case})
  set_tests_properties(ReportTest.${case} PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION
    "\\[  SKIPPED \\]")
endforeach()
set_tests_properties(ReportTest.ARunWritesALightReportDuringTheRunAndTheFullOneAtItsEnd
  PROPERTIES FIXTURES_SETUP report_run)
# The command rewrites report.html (atomically) and solutions/ while Chromium reads the page,
# and the interrupted report copies the run: they run one after the other.
set_tests_properties(ReportTest.CommandWritesEveryFigureAndTheSolutionsReproduceTheArchive
  ReportTest.HeadlessChromiumRendersEveryFigureAndTheScreenshotIsNotBlank
  ReportTest.AnInterruptedReportKillsItsSimulationsAndSaysSo
  ReportTest.AReportKilledOutrightLeavesNoSimulationRunning
  PROPERTIES FIXTURES_REQUIRED report_run RESOURCE_LOCK report_run)
