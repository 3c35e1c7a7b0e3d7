longjump_test(test_genome LABEL unit SOURCES test_genome.cpp LIBS longjump_common)
longjump_test(test_spea2 LABEL unit SOURCES test_spea2.cpp test_variation.cpp test_hypervolume.cpp
  LIBS longjump_spea2)
