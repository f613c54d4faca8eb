ptv_add_test(test_flow
  SOURCES test_series.cpp test_flowrate.cpp test_beverloo.cpp test_runs.cpp test_figures.cpp
  LIBS ptv::flow ptv::flow_figures ptv::plot
  LABELS unit
  TIMEOUT 120)

# Coverage of the flow-rate uncertainty over 4 x 1000 seeds (~1 min): opt-in.
ptv_add_test(test_flow_validation
  SOURCES test_flow_validation.cpp
  LIBS ptv::flow
  LABELS validation
  TIMEOUT 900)
