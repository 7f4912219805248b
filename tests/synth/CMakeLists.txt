gaml_add_test(test_synth
  SOURCES test_renderer.cpp test_categories.cpp test_scene.cpp test_dataset.cpp test_user_meshes.cpp
  LIBS pcl_gaml_synth pcl_gaml_io opencv_imgproc opencv_imgcodecs)
