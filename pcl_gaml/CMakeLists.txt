# pcl_gaml_core: types, keypoints, errors. Eigen + OpenCV core only, no PCL.
gaml_add_library(pcl_gaml_core
  SOURCES src/mesh.cpp src/rgbd_frame.cpp src/object_model.cpp src/keypoints.cpp
  PUBLIC Eigen3::Eigen opencv_core)

# pcl_gaml_io: PLY, images, BOP and Linemod_preprocessed datasets, atomic writes.
gaml_add_library(pcl_gaml_io
  SOURCES src/io/atomic_file.cpp
  PUBLIC pcl_gaml_core
  PRIVATE opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json yaml-cpp)
