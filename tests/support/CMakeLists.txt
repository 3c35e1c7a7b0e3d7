# What several test suites share: the DEM's small lab beds (lab_bed.hpp, header only, also the
# benchmarks'), and a reader of the Prometheus text exposition format, written from
# its documentation (the unit tests of the writer and the integration test of a scraped run).
add_library(longjump_test_prometheus STATIC prometheus_text.cpp)
target_include_directories(longjump_test_prometheus PUBLIC ${PROJECT_SOURCE_DIR})
longjump_target_warnings(longjump_test_prometheus)
