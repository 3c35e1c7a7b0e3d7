# The coupled body-sand evaluation at full size: seconds to a minute per case, so not `unit`; the
# full-strength comparisons take minutes: label `long`.
longjump_simulation_test(test_landing SUITE Landing SOURCES test_landing.cpp)
longjump_simulation_test(test_drag SUITE Drag SOURCES test_drag.cpp)
longjump_simulation_test(test_disk_size SUITE DiskSize SOURCES test_disk_size.cpp)

longjump_test(test_quick_run LABEL integration SOURCES test_quick_run.cpp LIBS)
target_compile_definitions(test_quick_run PRIVATE LONGJUMP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_quick_run longjump-master longjump-worker)
