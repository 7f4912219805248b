gaml_add_test(test_eval
  SOURCES test_metrics.cpp test_summary.cpp test_bop_results.cpp
  LIBS pcl_gaml_eval pcl_gaml_io)
