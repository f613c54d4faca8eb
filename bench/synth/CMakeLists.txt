add_executable(bench_synth bench_synth.cpp)
target_link_libraries(bench_synth PRIVATE ptv::synth benchmark::benchmark ptv_warnings)
