# downstream_find_package: cmake --install into a scratch prefix, then a separate project
# (tests/downstream/project) uses find_package(pcl_gaml) and links two of its targets.
# The install needs every installed target built, which `ctest` after the full build gives;
# With the Python module built, the installed package is imported from the prefix too.
# RUN_SERIAL keeps the downstream compile from competing with other tests on small machines.
if(GAML_SANITIZE)
  # It checks the installed package, not memory: its project is built without the sanitizers,
  # and an uninstrumented program cannot load the instrumented libraries (ASan must come first).
  return()
endif()
set(python_args "")
if(TARGET _pcl_gaml)
  set(python_args -DPYTHON=${Python3_EXECUTABLE} -DPYTHON_DIR=${GAML_PYTHON_INSTALL_DIR})
endif()
add_test(NAME downstream_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPROJECT_SRC=${CMAKE_CURRENT_SOURCE_DIR}/project ${python_args}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/downstream_work "-DGENERATOR=${CMAKE_GENERATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
set_tests_properties(downstream_find_package PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
