# pcl_gaml_io: PLY, OFF, images, BOP and Linemod_preprocessed datasets, atomic writes.
gaml_add_library(pcl_gaml_io
  SOURCES src/atomic_file.cpp src/io_util.cpp src/ply.cpp src/off.cpp src/image.cpp src/bop.cpp
          src/linemod_preprocessed.cpp src/dataset.cpp src/texture_colours.cpp
  PUBLIC pcl_gaml_core
  PRIVATE opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json yaml-cpp)
