# pcl_gaml_registration: keypoint vote clustering (MeanShift), weighted SVD pose,
# Ceres refinement and the estimator tying them together. Ceres stays private.
gaml_add_library(pcl_gaml_registration
  SOURCES
    src/keypoint_votes.cpp
    src/gaussian_mean_shift.cpp
    src/keypoint_vote_clustering.cpp
    src/weighted_rigid_fit.cpp
    src/transformation_estimation_weighted_svd.cpp
    src/ceres_pose_refinement.cpp
    src/dense_pose_search.cpp
    src/kabsch_rotation.cpp
    src/search_threads.cpp
    src/pose_symmetry.cpp
    src/model_point_index.cpp
    src/keypoint_pose_estimator.cpp
  PUBLIC pcl_gaml_core pcl_common pcl_kdtree pcl_search pcl_registration
  PRIVATE Ceres::ceres pcl_segmentation)
