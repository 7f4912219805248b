# Installs the built pcl_gaml into a scratch prefix, then configures, builds and runs a
# downstream project that finds it with find_package(pcl_gaml).
# cmake -DBUILD_DIR=... -DPROJECT_SRC=... -DWORK=... -DGENERATOR=... -P run_downstream.cmake
foreach(var BUILD_DIR PROJECT_SRC WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_downstream.cmake: -D${var}= is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "downstream: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "downstream: ${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

step("install into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
step("configure" ${CMAKE_COMMAND} -S ${PROJECT_SRC} -B ${WORK}/build -G ${GENERATOR}
     -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
step("build" ${CMAKE_COMMAND} --build ${WORK}/build)
step("run" ${WORK}/build/downstream_pose)
message(STATUS "${step_output}")
# The Python package, installed beside the libraries: imported from the prefix (not the build
# tree), it finds its libraries and the shipped model there.
if(DEFINED PYTHON AND IS_ABSOLUTE "${PYTHON_DIR}")
  message(STATUS "downstream: python import: skipped (GAML_PYTHON_INSTALL_DIR ${PYTHON_DIR} is not under the prefix)")
elseif(DEFINED PYTHON)
  step("python import" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} PYTHONDONTWRITEBYTECODE=1
       ${PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_python.py ${prefix})
  message(STATUS "${step_output}")
endif()
file(REMOVE_RECURSE ${WORK})
