gaml_add_test(test_cli SOURCES test_cli.cpp LIBS pcl_gaml_io pcl_gaml_eval opencv_imgproc)
target_compile_definitions(test_cli PRIVATE GAML_BINARY="$<TARGET_FILE:gaml>" GAML_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_cli gaml)

# gaml train / synth / eval killed with SIGKILL and run again (tests/cli/test_crash_safety.cpp).
gaml_add_test(test_crash_safety SOURCES test_crash_safety.cpp LIBS pcl_gaml_io)
target_compile_definitions(test_crash_safety PRIVATE GAML_BINARY="$<TARGET_FILE:gaml>")
add_dependencies(test_crash_safety gaml)

# gaml bench --load's competitor processes.
gaml_add_test(test_cpu_load SOURCES test_cpu_load.cpp LIBS gaml_cli)
