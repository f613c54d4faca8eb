# ptv_io: frame sources (images, video, Photron), CSV, HDF5 (H5MD).
# The only module that links HDF5; its public headers do not include it.
add_library(ptv_io
  src/natural_order.cpp
  src/frames.cpp
  src/image_folder.cpp
  src/image_header.cpp
  src/jpeg.cpp
  src/video.cpp
  src/photron.cpp
  src/photron_writer.cpp
  src/tracks_csv.cpp
  src/h5md_writer.cpp
  src/h5md_reader.cpp
  src/h5_util.cpp
  src/h5_outline.cpp
  src/export.cpp
  src/h5_isolated.cpp
)
add_library(ptv::io ALIAS ptv_io)
target_include_directories(ptv_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ptv_io PUBLIC ptv::core opencv_core
                             PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio hdf5::hdf5 JPEG::JPEG EXPAT::EXPAT ptv_warnings)
