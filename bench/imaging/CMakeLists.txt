# Per-frame detection time of each refinement method on a full 832 x 880 frame
# (~900 disks); Hough alone is the baseline ("the cost of accuracy").
add_executable(bench_imaging bench_detect.cpp)
target_link_libraries(bench_imaging PRIVATE ptv::imaging ptv::synth opencv_imgcodecs benchmark::benchmark ptv_warnings)
target_compile_definitions(bench_imaging PRIVATE PTV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
