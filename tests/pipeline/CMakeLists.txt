gaml_add_test(test_pipeline SOURCES test_pose_estimation.cpp test_frame_zoom.cpp test_scoring.cpp
  LIBS pcl_gaml_pipeline pcl_gaml_synth opencv_imgproc)
