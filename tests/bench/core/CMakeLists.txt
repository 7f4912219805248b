gaml_add_benchmark(bench_core
  SOURCES bench_core.cpp
  LIBS pcl_gaml_core)
target_include_directories(bench_core PRIVATE ${CMAKE_SOURCE_DIR}/tests/core)
