add_executable(bench_tracking bench_link.cpp)
target_link_libraries(bench_tracking PRIVATE ptv::tracking benchmark::benchmark ptv_warnings)
add_executable(bench_realtime bench_realtime.cpp)
target_link_libraries(bench_realtime PRIVATE ptv::pipeline ptv::synth ptv::io opencv_imgproc ptv_warnings)
