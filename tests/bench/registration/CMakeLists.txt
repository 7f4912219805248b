gaml_add_benchmark(bench_registration
  SOURCES bench_registration.cpp
  LIBS pcl_gaml_registration pcl_features)
target_include_directories(bench_registration PRIVATE ${CMAKE_SOURCE_DIR}/tests/registration)
