# pcl_gaml_eval: ADD / ADD-S (kd-tree) / AUC metrics, result summaries, BOP results CSV.
gaml_add_library(pcl_gaml_eval
  SOURCES src/metrics.cpp src/summary.cpp src/bop_results.cpp
  PUBLIC pcl_gaml_core
  PRIVATE pcl_gaml_io pcl_kdtree pcl_common)
