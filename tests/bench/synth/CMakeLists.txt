gaml_add_benchmark(bench_synth
  SOURCES bench_synth.cpp
  LIBS pcl_gaml_synth)
