# pcl_gaml_core: types, keypoints, errors. Eigen + OpenCV core only, no PCL.
gaml_add_library(pcl_gaml_core
  SOURCES src/mesh.cpp src/rgbd_frame.cpp src/object_model.cpp src/keypoints.cpp src/symmetry.cpp
  PUBLIC Eigen3::Eigen opencv_core)
