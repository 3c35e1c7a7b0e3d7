find_package(Eigen3 REQUIRED NO_MODULE)

# The simulation library: no I/O. Benchmark problems, and the musculoskeletal body.
add_library(longjump_sim STATIC
  sim/activation_spline.cpp
  sim/benchmark_problems.cpp
  sim/dem/dem_world.cpp
  sim/dem/settled_bed.cpp
  sim/body_model.cpp
  sim/body_state.cpp
  sim/flight.cpp
  sim/jump.cpp
  sim/landing.cpp
  sim/multibody.cpp
  sim/muscle.cpp
  sim/rft.cpp
  sim/rft_landing.cpp
  sim/sand_model.cpp
  sim/sand_pit.cpp)
target_include_directories(longjump_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_sim PUBLIC longjump_common Eigen3::Eigen)
longjump_target_warnings(longjump_sim)

# The problems behind one Evaluator interface, and validate_problem: what both binaries need of a
# problem beyond common/problem_info (its genome and objectives). The master validates every config
# with it (and tests/fuzz every fuzzed one) and can evaluate in process with it
# (master/in_process_evaluator.hpp); the worker serves it. No service code of either side is here.
add_library(longjump_problems STATIC evaluator.cpp)
target_include_directories(longjump_problems PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_problems PUBLIC longjump_sim longjump_common)
longjump_target_warnings(longjump_problems)

# The worker service: threads, the DEALER loop, and the simulate command's files.
add_library(longjump_worker STATIC
  coordinate_table.cpp
  evaluation_pool.cpp
  landing_figure.cpp
  sand_vtk_writer.cpp
  simulate_command.cpp
  sto_writer.cpp
  worker_service.cpp)
target_include_directories(longjump_worker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_worker PUBLIC longjump_problems longjump_sim longjump_common
  nlohmann_json::nlohmann_json)
longjump_target_warnings(longjump_worker)

add_executable(longjump-worker main.cpp)
target_link_libraries(longjump-worker PRIVATE longjump_worker CLI11::CLI11)
longjump_target_warnings(longjump-worker)
