# Google Benchmark binaries, one folder per module (bench_<module>). Run them by hand or
# through `gaml bench`; speed is never asserted in a test.
foreach(module core io eval filters registration synth learn pipeline)
  if(module STREQUAL "learn" AND NOT TARGET pcl_gaml_learn)
    continue()  # built without LibTorch (GAML_WITH_TORCH=OFF)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
