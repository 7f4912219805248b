# pcl_gaml_filters: RGB-D frame -> organized PCL cloud with normals, seed sampling and
# the per-seed context labels (segmentation + keypoint offsets).
gaml_add_library(pcl_gaml_filters
  SOURCES src/rgbd_to_cloud.cpp src/gradient_normals.cpp src/seed_sampler.cpp src/seed_labeler.cpp
  PUBLIC pcl_gaml_core pcl_common pcl_features pcl_filters pcl_search pcl_kdtree opencv_core)
