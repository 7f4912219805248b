gaml_add_test(test_registration
  SOURCES
    test_weighted_rigid_fit.cpp
    test_mean_shift.cpp
    test_keypoint_pose_estimator.cpp
    test_outliers.cpp
    test_ceres_refinement.cpp
    test_estimator_dense.cpp
    test_dense_pose_search.cpp
    test_dense_search_starts.cpp
    test_dense_search_prior.cpp
    test_pose_symmetry.cpp
    test_kabsch_rotation.cpp
    test_squared_bound.cpp
  LIBS pcl_gaml_registration pcl_features)
