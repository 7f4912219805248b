# The Python module's tests (pytest), against the module in the build tree. Skipped (with a
# status message from the top level) when the module is not built.
set(sanitize_env "")
if(GAML_SANITIZE)
  # The interpreter is not instrumented: the ASan runtime is preloaded so the module (which
  # is) can load; memory errors in our code are still caught. The interpreter's own exit-time
  # allocations are not ours, so leak checking is off for this one test.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${libasan}" OR NOT EXISTS "${libasan}")
    message(STATUS "pcl_gaml: python_pytest is not run under GAML_SANITIZE: no libasan.so from ${CMAKE_CXX_COMPILER}")
    return()
  endif()
  # libstdc++ is preloaded too: the interpreter does not link it, and ASan's __cxa_throw
  # interceptor, set up when ASan starts, must find it then (else the first C++ exception
  # the module throws is an ASan CHECK failure that kills the interpreter).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                  OUTPUT_VARIABLE libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(preload ${libasan})
  if(IS_ABSOLUTE "${libstdcxx}" AND EXISTS "${libstdcxx}")
    string(APPEND preload ":${libstdcxx}")
  endif()
  set(sanitize_env LD_PRELOAD=${preload} ASAN_OPTIONS=detect_leaks=0:halt_on_error=1)
endif()
add_test(NAME python_pytest
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${GAML_PYTHON_BUILD_DIR} PYTHONDONTWRITEBYTECODE=1 ${sanitize_env}
          ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_pytest PROPERTIES TIMEOUT 900)
