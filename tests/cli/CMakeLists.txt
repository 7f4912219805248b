gaml_add_test(test_cli SOURCES test_cli.cpp LIBS pcl_gaml_io pcl_gaml_eval opencv_imgproc)
target_compile_definitions(test_cli PRIVATE GAML_BINARY="$<TARGET_FILE:gaml>" GAML_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_cli gaml)
