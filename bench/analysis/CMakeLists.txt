add_executable(bench_analysis bench_analysis.cpp)
target_link_libraries(bench_analysis PRIVATE ptv::analysis benchmark::benchmark ptv_warnings)
