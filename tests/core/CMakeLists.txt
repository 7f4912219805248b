gaml_add_test(test_core
  SOURCES test_keypoints.cpp test_mesh.cpp test_rgbd_frame.cpp test_pose.cpp test_symmetry.cpp
  LIBS pcl_gaml_core)
