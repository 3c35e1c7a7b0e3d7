# The simulation library: no I/O (the benchmark problems now, the body and the sand later).
add_library(longjump_sim STATIC
  sim/benchmark_problems.cpp)
target_include_directories(longjump_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_sim PUBLIC longjump_proto)
longjump_target_warnings(longjump_sim)

# The worker service: evaluators, threads, the DEALER loop.
add_library(longjump_worker STATIC
  evaluator.cpp
  evaluation_pool.cpp
  worker_service.cpp)
target_include_directories(longjump_worker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_worker PUBLIC longjump_sim longjump_common)
longjump_target_warnings(longjump_worker)

add_executable(longjump-worker main.cpp)
target_link_libraries(longjump-worker PRIVATE longjump_worker CLI11::CLI11)
longjump_target_warnings(longjump-worker)
