gaml_add_test(test_learn
  SOURCES test_meta_learner.cpp test_training.cpp test_model_file.cpp test_fuzz_regressions.cpp test_network_math.cpp test_heap_reserve.cpp
  LIBS pcl_gaml_learn opencv_imgproc)
# detail::oneDnnLinear beside LibTorch's own oneDNN products: its own binary, since it needs
# LibTorch's headers, which the learn library keeps private.
gaml_add_test(test_onednn_linear
  SOURCES test_onednn_linear.cpp ${CMAKE_SOURCE_DIR}/learn/src/onednn_linear.cpp
  LIBS pcl_gaml_core ${TORCH_LIBRARIES} DNNL::dnnl)
target_include_directories(test_onednn_linear PRIVATE ${CMAKE_SOURCE_DIR}/learn/src)
target_include_directories(test_onednn_linear SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
