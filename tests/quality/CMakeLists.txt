# All five problems run in CI: each is 5 runs of about 2 s.
longjump_test(test_quality LABEL integration SOURCES test_quality.cpp LIBS)
target_compile_definitions(test_quality PRIVATE LONGJUMP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_quality longjump-master longjump-worker)
