# pcl_gaml_pipeline: GamlPoseEstimation (filters -> learn -> registration), the few-shot
# dataset evaluation protocol (also split over MPI ranks), result overlays, and PoseTracker.
gaml_add_library(pcl_gaml_pipeline
  SOURCES src/gaml_pose_estimation.cpp src/gaml_pose_estimation_regions.cpp src/dataset_evaluation.cpp src/overlay.cpp src/model_colours.cpp
          src/frame_zoom.cpp src/object_regions.cpp src/surface_regions.cpp src/multi_object_estimation.cpp src/distributed_evaluation.cpp
          src/pose_tracker.cpp src/machine_load.cpp src/shared_surface.cpp src/points_within.cpp
  PUBLIC pcl_gaml_core pcl_gaml_parallel pcl_gaml_io pcl_gaml_eval pcl_gaml_filters pcl_gaml_learn pcl_gaml_registration
  PRIVATE opencv_imgproc pcl_segmentation)
