add_executable(bench_body bench_body.cpp)
target_link_libraries(bench_body PRIVATE longjump_sim benchmark::benchmark)
longjump_target_warnings(bench_body)
