# The Python module's tests (pytest), against the module in the build tree. Skipped (with a
# status message from the top level) when the module is not built.
add_test(NAME python_pytest
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${GAML_PYTHON_BUILD_DIR} PYTHONDONTWRITEBYTECODE=1
          ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_pytest PROPERTIES TIMEOUT 900)
