gaml_add_test(test_filters
  SOURCES test_rgbd_to_cloud.cpp test_seed_sampler.cpp test_seed_labeler.cpp
  LIBS pcl_gaml_filters)
