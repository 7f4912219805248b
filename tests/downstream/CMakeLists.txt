# downstream_find_package: cmake --install into a scratch prefix, then a separate project
# (tests/downstream/project) uses find_package(pcl_gaml) and links two of its targets.
# The install needs every installed target built, which `ctest` after the full build gives;
# RUN_SERIAL keeps the downstream compile from competing with other tests on small machines.
add_test(NAME downstream_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPROJECT_SRC=${CMAKE_CURRENT_SOURCE_DIR}/project
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/downstream_work "-DGENERATOR=${CMAKE_GENERATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
set_tests_properties(downstream_find_package PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
