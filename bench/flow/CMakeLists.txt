add_executable(bench_flow bench_flow.cpp)
target_link_libraries(bench_flow PRIVATE ptv::flow ptv::flow_figures benchmark::benchmark ptv_warnings)
