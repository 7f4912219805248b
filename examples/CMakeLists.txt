# Example programs, one concept each (the usage line is at the top of each main file).
#   linemod_fewshot - the paper's few-shot LineMOD protocol (novel objects 13, 14, 15)
#   pcl_pipeline    - GAML between stock PCL stages: RgbdToCloud -> GAML -> VoxelGrid/SOR -> ICP
#   batch_clouds    - a folder of organized PCDs -> BOP results CSV
# The logic of linemod_fewshot, batch_clouds and pcl_pipeline's ICP stage lives in small
# libraries so that tests/examples can run it on generated datasets of the same layout.
if(NOT TARGET pcl_gaml_pipeline)
  message(STATUS "examples: skipped (they need the learned pipeline, GAML_WITH_TORCH=ON)")
  return()
endif()

add_library(gaml_example_common STATIC common/example_common.cpp)
target_include_directories(gaml_example_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(gaml_example_common PUBLIC gaml_cli pcl_gaml_pipeline pcl_gaml_io pcl_gaml_learn)
target_compile_definitions(gaml_example_common PRIVATE
  GAML_EXAMPLES_DEFAULT_MODEL="${CMAKE_SOURCE_DIR}/share/models/gaml_pbr_gnn.model"
  GAML_EXAMPLES_DEFAULT_FRAME_MODEL="${CMAKE_SOURCE_DIR}/share/models/gaml_pbr_gnn_frames.model")
target_compile_options(gaml_example_common PRIVATE ${GAML_WARNINGS})

add_library(gaml_example_linemod STATIC linemod_fewshot/linemod_fewshot.cpp)
target_include_directories(gaml_example_linemod PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/linemod_fewshot)
target_link_libraries(gaml_example_linemod PUBLIC gaml_example_common pcl_gaml_eval)
target_compile_options(gaml_example_linemod PRIVATE ${GAML_WARNINGS})

add_library(gaml_example_batch STATIC batch_clouds/batch_clouds.cpp)
target_include_directories(gaml_example_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/batch_clouds)
target_link_libraries(gaml_example_batch PUBLIC gaml_example_common pcl_gaml_eval pcl_gaml_filters
                                         PRIVATE pcl_io pcl_features)
target_compile_options(gaml_example_batch PRIVATE ${GAML_WARNINGS})

add_library(gaml_example_icp STATIC pcl_pipeline/icp_refinement.cpp)
target_include_directories(gaml_example_icp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/pcl_pipeline)
target_link_libraries(gaml_example_icp PUBLIC pcl_gaml_filters pcl_gaml_core
                                       PRIVATE pcl_filters pcl_registration opencv_imgproc)
target_compile_options(gaml_example_icp PRIVATE ${GAML_WARNINGS})

add_executable(linemod_fewshot linemod_fewshot/main.cpp)
target_link_libraries(linemod_fewshot PRIVATE gaml_passive_openmp gaml_example_linemod)

add_executable(pcl_pipeline pcl_pipeline/pcl_pipeline.cpp)
target_link_libraries(pcl_pipeline PRIVATE gaml_passive_openmp gaml_example_common gaml_example_icp pcl_gaml_eval)

add_executable(batch_clouds batch_clouds/main.cpp)
target_link_libraries(batch_clouds PRIVATE gaml_passive_openmp gaml_example_batch)

foreach(example linemod_fewshot pcl_pipeline batch_clouds)
  target_compile_options(${example} PRIVATE ${GAML_WARNINGS})
endforeach()
