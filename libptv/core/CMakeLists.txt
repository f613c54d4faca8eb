add_library(ptv_core
  src/error.cpp
  src/option_ref.cpp
  src/tables.cpp
  src/output_dir.cpp
  src/inputs.cpp
  src/json.cpp
  src/progress.cpp
  src/config.cpp
  src/geometry.cpp
  src/cell_outline.cpp
  src/csv.cpp
  src/format.cpp
)
add_library(ptv::core ALIAS ptv_core)
target_include_directories(ptv_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                               PRIVATE ptv_warnings)
