gaml_add_test(test_io
  SOURCES test_ply.cpp test_off.cpp test_image.cpp test_bop.cpp test_linemod_preprocessed.cpp test_dataset.cpp test_fuzz_regressions.cpp test_atomic_file.cpp
  LIBS pcl_gaml_io opencv_imgcodecs nlohmann_json::nlohmann_json)
