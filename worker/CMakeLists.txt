find_package(Eigen3 REQUIRED NO_MODULE)

# The simulation library: the musculoskeletal body, its muscles and the sand, on plain structs.
# No I/O and no protobuf: it links Eigen alone, so that an include of a generated message (or of
# common/config.hpp) here does not compile. The config's side is model_config.hpp's builders.
add_library(longjump_sim STATIC
  sim/activation_spline.cpp
  sim/dem/dem_world.cpp
  sim/dem/pair_forces.cpp
  sim/dem/pair_forces_avx2.cpp
  sim/dem/pair_forces_portable.cpp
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
  sim/sand_pit.cpp)
target_include_directories(longjump_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_sim PUBLIC Eigen3::Eigen)
longjump_target_warnings(longjump_sim)
# The disk-pair kernels (sim/dem/pair_forces.cpp). Their 32-byte lane vectors pass by value
# between internal, inlined functions, so GCC's note that such a call has another ABI with AVX
# than without (-Wpsabi) concerns no call that exists. The AVX2 one is chosen at run time where
# the processor has it. A kernel must round as the scalar law does: not -mfma, nor AVX-512, in
# which GCC 12 fused a multiply and an add (vfmsubadd) despite -ffp-contract=off, and the forces
# differed in their last bits (Dem.EveryDiskPairKernelGivesTheSameBits fails on such a build).
set_source_files_properties(sim/dem/pair_forces_portable.cpp sim/dem/pair_forces_avx2.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-psabi")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|i.86")
  set_source_files_properties(sim/dem/pair_forces_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-mavx2;-mno-fma")
endif()

# The problems behind one Evaluator interface, and validate_problem: what both binaries need of a
# problem beyond common/problem_info (its genome and objectives): the benchmark problems, the
# builders of the simulation's models from a config, and the outcome's objectives. The master validates every config
# with it (and tests/fuzz every fuzzed one) and can evaluate in process with it
# (master/in_process_evaluator.hpp); the worker serves it. No service code of either side is here.
add_library(longjump_problems STATIC
  benchmark_problems.cpp
  body_model_config.cpp
  evaluator.cpp
  objective_values.cpp
  sand_model_config.cpp)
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
