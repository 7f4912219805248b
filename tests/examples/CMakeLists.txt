# Tests of the example programs (examples/): their libraries through GoogleTest, and the
# binaries end to end (exit codes, messages) by run_examples.sh. Skipped without the examples.
if(NOT TARGET linemod_fewshot OR NOT TARGET batch_clouds OR NOT TARGET pcl_pipeline)
  return()
endif()

gaml_add_test(test_examples
  SOURCES test_linemod_fewshot.cpp test_linemod_vga.cpp test_batch_clouds.cpp test_icp_refinement.cpp
  LIBS gaml_example_linemod gaml_example_batch gaml_example_icp pcl_gaml_synth pcl_gaml_learn pcl_gaml_io pcl_io opencv_imgproc)

add_executable(make_untrained_model make_untrained_model.cpp)
target_link_libraries(make_untrained_model PRIVATE pcl_gaml_learn)
target_compile_options(make_untrained_model PRIVATE ${GAML_WARNINGS})

add_test(NAME examples_end_to_end
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_examples.sh $<TARGET_FILE:gaml> $<TARGET_FILE:make_untrained_model>
          $<TARGET_FILE:linemod_fewshot> $<TARGET_FILE:pcl_pipeline> $<TARGET_FILE:batch_clouds>
          ${CMAKE_CURRENT_BINARY_DIR}/end_to_end)
set_tests_properties(examples_end_to_end PROPERTIES TIMEOUT 600)
