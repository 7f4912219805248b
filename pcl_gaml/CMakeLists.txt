# The PCL-free and I/O modules, one library each (TEASER++-style split):
#   parallel - the processes of one job (MPI under mpirun), work splits, job progress
#   core  - types, keypoints, errors (Eigen + OpenCV core)
#   io    - PLY, images, BOP and Linemod_preprocessed datasets, atomic writes
#   eval  - ADD / ADD-S / AUC metrics, summaries, BOP results CSV (PCL kd-tree)
#   synth - CPU renderer, procedural categories, MCMS-style dataset generator
# pipeline/ (GamlPoseEstimation) needs learn/ and is added from the top level.
foreach(module parallel core io eval synth)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
