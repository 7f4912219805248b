# The argument parser, exit codes and error mapping, shared with examples/; the benchmarks'
# CPU competitor.
add_library(gaml_cli STATIC cli.cpp cpu_load.cpp)
target_include_directories(gaml_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaml_cli PUBLIC pcl_gaml_core pcl_gaml_parallel)
target_compile_options(gaml_cli PRIVATE ${GAML_WARNINGS})

# OMP_WAIT_POLICY=PASSIVE with a short spin first (GOMP_SPINCOUNT=10000) unless the environment
# sets either, compiled into each executable
# that links this (it must be in the executable: openmp_wait_policy.cpp says why).
add_library(gaml_passive_openmp INTERFACE)
target_sources(gaml_passive_openmp INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/openmp_wait_policy.cpp)

add_executable(gaml main.cpp commands.cpp plot.cpp cmd_version.cpp cmd_keypoints.cpp cmd_synth.cpp)
target_link_libraries(gaml PRIVATE gaml_cli gaml_passive_openmp pcl_gaml_core pcl_gaml_io pcl_gaml_synth opencv_imgproc nlohmann_json::nlohmann_json)
if(TARGET pcl_gaml_learn)
  # The learned commands exist only in a build with LibTorch.
  target_sources(gaml PRIVATE cmd_train.cpp cmd_register.cpp cmd_estimate.cpp cmd_eval.cpp cmd_demo.cpp
                              cmd_bench.cpp cmd_track.cpp cmd_crops.cpp eval_report.cpp pipeline_args.cpp mesh_view_args.cpp)
  target_link_libraries(gaml PRIVATE pcl_gaml_learn pcl_gaml_pipeline)
  target_compile_definitions(gaml PRIVATE GAML_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(gaml PRIVATE GAML_WITH_LEARN=1)
endif()
target_compile_options(gaml PRIVATE ${GAML_WARNINGS})
target_compile_definitions(gaml PRIVATE GAML_VERSION="${PROJECT_VERSION}")
install(TARGETS gaml EXPORT pcl_gamlTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
