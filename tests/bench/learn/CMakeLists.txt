gaml_add_benchmark(bench_learn SOURCES bench_learn.cpp LIBS pcl_gaml_learn opencv_imgproc ${TORCH_LIBRARIES})
target_include_directories(bench_learn SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
