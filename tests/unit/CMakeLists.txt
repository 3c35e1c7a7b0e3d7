longjump_test(test_genome LABEL unit SOURCES test_genome.cpp LIBS longjump_common)
longjump_test(test_config LABEL unit SOURCES test_config.cpp LIBS longjump_common)
longjump_test(test_utf8_text LABEL unit SOURCES test_utf8_text.cpp LIBS longjump_common)
longjump_test(test_open_file_limit LABEL unit SOURCES test_open_file_limit.cpp LIBS longjump_common)
longjump_test(test_spea2 LABEL unit SOURCES test_spea2.cpp test_variation.cpp test_hypervolume.cpp
  LIBS longjump_spea2)
longjump_test(test_scheduler LABEL unit SOURCES test_scheduler.cpp LIBS longjump_master)
longjump_test(test_failure_tally LABEL unit SOURCES test_failure_tally.cpp LIBS longjump_master)
longjump_test(test_memory_limit LABEL unit SOURCES test_memory_limit.cpp LIBS longjump_master)
longjump_test(test_checkpoint LABEL unit SOURCES test_checkpoint.cpp LIBS longjump_master)
longjump_test(test_run_state LABEL unit SOURCES test_run_state.cpp LIBS longjump_master)
longjump_test(test_envelope LABEL unit SOURCES test_envelope.cpp LIBS longjump_master)
longjump_test(test_message_handler LABEL unit SOURCES test_message_handler.cpp
  LIBS longjump_master_core)
# The fuzz targets' committed corpus and every input that once crashed one (tests/fuzz).
longjump_test(test_fuzz_inputs LABEL unit SOURCES test_fuzz_inputs.cpp LIBS longjump_fuzz_seeds)
target_compile_definitions(test_fuzz_inputs PRIVATE
  LONGJUMP_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz")
longjump_test(test_curve LABEL unit SOURCES test_curve_keys.cpp test_curve_allow_list.cpp
  LIBS longjump_master)
longjump_test(test_benchmark_problems LABEL unit SOURCES test_benchmark_problems.cpp LIBS longjump_problems)
longjump_test(test_muscle LABEL unit SOURCES test_muscle.cpp test_activation_spline.cpp LIBS longjump_sim)
longjump_test(test_body LABEL unit SOURCES test_body.cpp LIBS longjump_problems)
longjump_test(test_dem LABEL unit SOURCES test_dem.cpp LIBS longjump_sim)
longjump_test(test_sand_bed LABEL unit SOURCES test_sand_bed.cpp LIBS longjump_problems)
longjump_test(test_capsule_contact LABEL unit SOURCES test_capsule_contact.cpp LIBS longjump_sim)
longjump_test(test_rft LABEL unit SOURCES test_rft.cpp LIBS longjump_sim)
# The report's pure parts; its page is read back with libxml2 (deploy/install-deps.sh).
find_package(LibXml2 REQUIRED)
longjump_test(test_report LABEL unit SOURCES test_report.cpp
  LIBS longjump_master LibXml2::LibXml2)
# The master's metrics (exposition read back by tests/support's reader) and the JSON log lines.
longjump_test(test_metrics LABEL unit SOURCES test_metrics.cpp
  LIBS longjump_metrics longjump_test_prometheus)
longjump_test(test_json_log LABEL unit SOURCES test_json_log.cpp
  LIBS longjump_common nlohmann_json::nlohmann_json)
longjump_test(test_status_line LABEL unit SOURCES test_status_line.cpp LIBS longjump_common)
longjump_test(test_evaluator LABEL unit SOURCES test_evaluator.cpp LIBS longjump_problems)
