gaml_add_benchmark(bench_filters
  SOURCES bench_filters.cpp
  LIBS pcl_gaml_filters)
target_include_directories(bench_filters PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../filters)
