# SPEA2 alone: pure, no I/O, tested on its own.
add_library(longjump_spea2 STATIC
  spea2/spea2.cpp
  spea2/hypervolume.cpp)
target_include_directories(longjump_spea2 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_spea2 PUBLIC longjump_common)
longjump_target_warnings(longjump_spea2)

# The master's metrics: the snapshot, its text exposition, and the HTTP server that serves it
# (cpp-httplib, from Debian's libcpp-httplib-dev: a shared library there, found by pkg-config).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(longjump_metrics STATIC
  metrics/exposition.cpp
  metrics/histogram.cpp
  metrics/latency_tracker.cpp
  metrics/server.cpp
  metrics/snapshot.cpp)
target_include_directories(longjump_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_metrics PUBLIC longjump_common PRIVATE PkgConfig::HTTPLIB)
longjump_target_warnings(longjump_metrics)

# The master's protocol state and checkpoint files, without a socket: the scheduler, the handling
# of one incoming message, the drop counters and the rate-limited lines on peers (and the
# evaluation latency, from the metrics), the checkpoint codec. What tests/fuzz links.
add_library(longjump_master_core STATIC
  checkpoint_checksum.cpp
  checkpoint_content.cpp
  checkpoint_store.cpp
  drop_log.cpp
  message_handler.cpp
  peer_log_budget.cpp
  scheduler.cpp)
target_include_directories(longjump_master_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_master_core PUBLIC longjump_common longjump_metrics)
longjump_target_warnings(longjump_master_core)

# The master service: sockets and their CURVE security, local workers, metrics publishing,
# outputs, the run driver, and the report (which runs the worker binary to re-simulate, for the
# files it writes). It links the problems (longjump_problems: validation, the in-process
# evaluator), never the worker's service code.
add_library(longjump_master STATIC
  curve_allow_list.cpp
  curve_server.cpp
  failure_tally.cpp
  in_process_evaluator.cpp
  keygen_command.cpp
  local_workers.cpp
  master_service.cpp
  metrics_publisher.cpp
  endpoint_file.cpp
  output_lock.cpp
  outputs.cpp
  report/animation.cpp
  report/page.cpp
  report/page_assets.cpp
  report/report.cpp
  report/resimulate.cpp
  report/run_record.cpp
  report/selection.cpp
  report/solution_files.cpp
  report/svg_chart.cpp
  memory_limit.cpp
  run_driver.cpp
  run_state.cpp
  zap_handler.cpp)
target_include_directories(longjump_master PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(longjump_master PUBLIC longjump_master_core longjump_spea2 longjump_common
  longjump_metrics longjump_problems
  nlohmann_json::nlohmann_json)
longjump_target_warnings(longjump_master)

add_executable(longjump-master main.cpp)
target_link_libraries(longjump-master PRIVATE longjump_master CLI11::CLI11)
longjump_target_warnings(longjump-master)
# The embedded mode spawns the worker from the same bin/ directory.
add_dependencies(longjump-master longjump-worker)
