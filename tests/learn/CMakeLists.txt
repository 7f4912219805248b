gaml_add_test(test_learn
  SOURCES test_meta_learner.cpp test_training.cpp test_model_file.cpp test_fuzz_regressions.cpp test_network_math.cpp test_heap_reserve.cpp
  LIBS pcl_gaml_learn opencv_imgproc)
