gaml_add_test(test_pipeline SOURCES test_pose_estimation.cpp test_points_within.cpp test_frame_zoom.cpp test_surface_regions.cpp test_scoring.cpp
  test_machine_load.cpp test_shared_surface.cpp
  LIBS pcl_gaml_pipeline pcl_gaml_synth opencv_imgproc)
# With the shipped model: what needs a trained network (instances, registration from a mesh, tracking).
gaml_add_test(test_pipeline_trained SOURCES test_instances.cpp test_tracking.cpp test_refocus.cpp test_network_threads.cpp test_camera_frame_model.cpp test_absent_objects.cpp test_context_source.cpp LIBS pcl_gaml_pipeline pcl_gaml_synth)
target_compile_definitions(test_pipeline_trained PRIVATE
  GAML_SHIPPED_MODEL="${CMAKE_SOURCE_DIR}/share/models/gaml_pbr_gnn.model"
  GAML_SHIPPED_FRAME_MODEL="${CMAKE_SOURCE_DIR}/share/models/gaml_pbr_gnn_frames.model")
