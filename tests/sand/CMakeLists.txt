# The sand on its own at the size of a heap: a minute per column, so not `unit`.
longjump_simulation_test(test_column_collapse SUITE ColumnCollapse SOURCES test_column_collapse.cpp)
