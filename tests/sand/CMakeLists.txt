# The sand on its own at the size of a heap: a minute per column, so not `unit`.
longjump_simulation_test(test_column_collapse SUITE ColumnCollapse SOURCES test_column_collapse.cpp)
# The sand against published granular laws, with rigid intruders (sand_lab): seconds to a minute
# per law in CI, more positions along the bed under `long`.
longjump_simulation_test(test_granular_laws SUITE GranularLaws SOURCES test_granular_laws.cpp
  sand_lab.cpp)
# Not a test: the sled and the landing on shifted pits with config overrides, for the studies of
# bench/RESULTS.md ("The contacts' stiffness").
add_executable(probe_sand probe_sand.cpp sand_lab.cpp ../landing/shifted_pits.cpp)
target_link_libraries(probe_sand PRIVATE longjump_problems)
longjump_target_warnings(probe_sand)
# The resistive-force pit (sand.mode RFT) against the same laws: milliseconds, no bed.
longjump_simulation_test(test_rft_laws SUITE RftLaws SOURCES test_rft_laws.cpp)
