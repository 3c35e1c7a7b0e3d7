# The sand on its own at the size of a heap: a minute per column, so not `unit`.
longjump_simulation_test(test_column_collapse SUITE ColumnCollapse SOURCES test_column_collapse.cpp)
# The sand against published granular laws, with rigid intruders (sand_lab): seconds to a minute
# per law in CI, more positions along the bed under `long`.
longjump_simulation_test(test_granular_laws SUITE GranularLaws SOURCES test_granular_laws.cpp
  sand_lab.cpp)
