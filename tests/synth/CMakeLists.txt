gaml_add_test(test_synth
  SOURCES test_renderer.cpp test_categories.cpp test_scene.cpp test_dataset.cpp test_user_meshes.cpp test_mesh_views.cpp test_fuzz_regressions.cpp
  LIBS pcl_gaml_synth pcl_gaml_io opencv_imgproc opencv_imgcodecs)

# A mesh checker for scripts/real_meshes (not a test): loads each file named on stdin.
add_executable(check_user_meshes check_user_meshes.cpp)
target_link_libraries(check_user_meshes PRIVATE pcl_gaml_synth)
target_compile_options(check_user_meshes PRIVATE ${GAML_WARNINGS})
