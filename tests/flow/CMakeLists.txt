ptv_add_test(test_flow
  SOURCES test_series.cpp test_flowrate.cpp test_beverloo.cpp test_runs.cpp
  LIBS ptv::flow
  LABELS unit
  TIMEOUT 120)
