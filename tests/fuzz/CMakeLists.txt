# libFuzzer harnesses, one executable per loader (-DGAML_FUZZ=ON, clang; scripts/fuzz builds and
# runs them). The libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined by the
# top-level CMakeLists; the harnesses link the fuzzer's main with -fsanitize=fuzzer.
set(GAML_FUZZ_TARGETS)

function(gaml_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${ARG_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_compile_options(fuzz_${name} PRIVATE ${GAML_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(GAML_FUZZ_TARGETS ${GAML_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

gaml_add_fuzzer(ply SOURCES fuzz_ply.cpp LIBS pcl_gaml_io)
gaml_add_fuzzer(off SOURCES fuzz_off.cpp LIBS pcl_gaml_io)
gaml_add_fuzzer(image SOURCES fuzz_image.cpp LIBS pcl_gaml_io)
foreach(file scene_gt scene_camera scene_gt_info models_info)
  gaml_add_fuzzer(bop_${file} SOURCES fuzz_bop_${file}.cpp LIBS pcl_gaml_io opencv_imgcodecs)
endforeach()
foreach(file gt info)
  gaml_add_fuzzer(linemod_${file} SOURCES fuzz_linemod_${file}.cpp LIBS pcl_gaml_io opencv_imgcodecs)
endforeach()
gaml_add_fuzzer(bop_results SOURCES fuzz_bop_results.cpp LIBS pcl_gaml_eval)
# The container reader without LibTorch: its sources compiled in (model.cpp needs LibTorch).
gaml_add_fuzzer(container
  SOURCES fuzz_container.cpp ${PROJECT_SOURCE_DIR}/learn/src/container.cpp
          ${PROJECT_SOURCE_DIR}/learn/src/embedding.cpp ${PROJECT_SOURCE_DIR}/learn/src/config_json.cpp
  LIBS pcl_gaml_io nlohmann_json::nlohmann_json)
target_include_directories(fuzz_container PRIVATE ${PROJECT_SOURCE_DIR}/learn/include)
gaml_add_fuzzer(user_mesh SOURCES fuzz_user_mesh.cpp LIBS pcl_gaml_synth)

add_custom_target(gaml_fuzzers DEPENDS ${GAML_FUZZ_TARGETS})
