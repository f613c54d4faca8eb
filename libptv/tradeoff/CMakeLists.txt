# ptv::tradeoff — what accuracy costs in time (`ptv tradeoff`): rendered
# footage with known truth (synth) through the pipeline's detect+link chain,
# the velocity estimators and the DEM's numerics against references (a DEM
# discharge through dem_summary), scored, timed and drawn. Its own module so
# the pipeline links neither synth nor the DEM.
add_library(ptv_tradeoff
  src/tradeoff.cpp
  src/tradeoff_silo.cpp
  src/tradeoff_velocity.cpp
  src/tradeoff_dem.cpp
)
add_library(ptv::tradeoff ALIAS ptv_tradeoff)
target_include_directories(ptv_tradeoff PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_tradeoff PUBLIC ptv::core
                                   PRIVATE ptv::pipeline ptv::synth ptv::dem_summary ptv::analysis ptv::plot ptv_warnings)
