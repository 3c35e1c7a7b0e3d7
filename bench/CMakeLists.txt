add_executable(bench_body bench_body.cpp)
target_link_libraries(bench_body PRIVATE longjump_problems benchmark::benchmark)
longjump_target_warnings(bench_body)

add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE longjump_sim benchmark::benchmark benchmark::benchmark_main)
longjump_target_warnings(bench_dem)

add_executable(bench_landing bench_landing.cpp)
target_link_libraries(bench_landing PRIVATE longjump_problems benchmark::benchmark)
longjump_target_warnings(bench_landing)

add_executable(bench_spea2 bench_spea2.cpp)
target_link_libraries(bench_spea2 PRIVATE longjump_spea2 benchmark::benchmark)
longjump_target_warnings(bench_spea2)

# The LIGGGHTS peer's input (bench/liggghts/run.sh).
add_executable(write_liggghts_bed liggghts/write_liggghts_bed.cpp)
target_link_libraries(write_liggghts_bed PRIVATE longjump_sim)
longjump_target_warnings(write_liggghts_bed)
