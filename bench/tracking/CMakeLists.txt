add_executable(bench_tracking bench_link.cpp)
target_link_libraries(bench_tracking PRIVATE ptv::tracking benchmark::benchmark ptv_warnings)
