add_library(ptv_compare src/compare.cpp)
add_library(ptv::compare ALIAS ptv_compare)
target_include_directories(ptv_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_compare PUBLIC ptv::core ptv::analysis PRIVATE ptv_warnings)

# The comparison's figures (figures.hpp).
add_library(ptv_compare_figures src/figures.cpp)
add_library(ptv::compare_figures ALIAS ptv_compare_figures)
target_include_directories(ptv_compare_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)  # (the same headers; for the install rules)
target_link_libraries(ptv_compare_figures PUBLIC ptv::compare ptv::plot PRIVATE ptv_warnings)
