# The coupled body-sand evaluation at full size: seconds to a minute per case, so not `unit`; the
# full-strength comparisons take minutes: label `long`.
longjump_simulation_test(test_landing SUITE Landing SOURCES test_landing.cpp shifted_pits.cpp)
longjump_simulation_test(test_drag SUITE Drag SOURCES test_drag.cpp)
longjump_simulation_test(test_disk_size SUITE DiskSize SOURCES test_disk_size.cpp shifted_pits.cpp)
# Long only: the contacts' stiffness, default against four times (about 5 minutes).
longjump_simulation_test(test_stiffness SUITE Stiffness SOURCES test_stiffness.cpp shifted_pits.cpp)

longjump_test(test_quick_run LABEL integration SOURCES test_quick_run.cpp LIBS)
target_compile_definitions(test_quick_run PRIVATE LONGJUMP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_quick_run longjump-master longjump-worker)
