ptv_add_test(test_io_frames SOURCES test_frames.cpp test_photron.cpp test_video.cpp test_bad_frames.cpp
             LIBS ptv::io opencv_imgcodecs opencv_imgproc opencv_videoio LABELS unit)
ptv_add_test(test_io_tables SOURCES test_tracks_csv.cpp test_h5md.cpp LIBS ptv::io hdf5::hdf5 LABELS unit)
