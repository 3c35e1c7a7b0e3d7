longjump_test(test_genome LABEL unit SOURCES test_genome.cpp LIBS longjump_common)
longjump_test(test_config LABEL unit SOURCES test_config.cpp LIBS longjump_common)
longjump_test(test_spea2 LABEL unit SOURCES test_spea2.cpp test_variation.cpp test_hypervolume.cpp
  LIBS longjump_spea2)
longjump_test(test_scheduler LABEL unit SOURCES test_scheduler.cpp LIBS longjump_master)
longjump_test(test_checkpoint LABEL unit SOURCES test_checkpoint.cpp LIBS longjump_master)
longjump_test(test_envelope LABEL unit SOURCES test_envelope.cpp LIBS longjump_master)
longjump_test(test_benchmark_problems LABEL unit SOURCES test_benchmark_problems.cpp LIBS longjump_sim)
longjump_test(test_muscle LABEL unit SOURCES test_muscle.cpp test_activation_spline.cpp LIBS longjump_sim)
