# summary.json of a short DEM discharge: every observable of analysis's table.
ptv_add_test(test_dem_summary SOURCES test_summary.cpp LIBS ptv::dem_summary LABELS accuracy TIMEOUT 120)
