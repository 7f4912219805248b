# The Python package `pcl_gaml` (pybind11): pcl_gaml/__init__.py + the compiled _pcl_gaml.
# Build tree: ${CMAKE_CURRENT_BINARY_DIR}/pcl_gaml/ (PYTHONPATH=${GAML_PYTHON_BUILD_DIR}).
# Install: ${CMAKE_INSTALL_PREFIX}/${GAML_PYTHON_INSTALL_DIR}/pcl_gaml/.
set(GAML_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "PYTHONPATH of the built pcl_gaml package")
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/pcl_gaml)

# Where Debian's python3 looks: /usr/lib/python3/dist-packages for the /usr prefix,
# <prefix>/lib/python3.X/dist-packages otherwise (/usr/local's is on its sys.path).
# Relative paths are under the install prefix (so `cmake --install --prefix` stays inside it).
set(py_version "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr" AND Python3_SITEARCH MATCHES "/python3/dist-packages$")
  set(default_dir "lib/python3/dist-packages")
elseif(Python3_SITEARCH MATCHES "dist-packages")
  set(default_dir "lib/python${py_version}/dist-packages")
else()
  set(default_dir "lib/python${py_version}/site-packages")
endif()
set(GAML_PYTHON_INSTALL_DIR "${default_dir}" CACHE STRING
    "Where cmake --install puts the pcl_gaml Python package (relative: under CMAKE_INSTALL_PREFIX)")

pybind11_add_module(_pcl_gaml MODULE NO_EXTRAS src/module.cpp src/convert.cpp src/data.cpp src/pipeline.cpp)
target_link_libraries(_pcl_gaml PRIVATE pcl_gaml_pipeline pcl_gaml_synth pcl_gaml_io pcl_gaml_eval opencv_imgproc
                      ${CMAKE_DL_LIBS})
target_compile_options(_pcl_gaml PRIVATE ${GAML_WARNINGS})
target_compile_definitions(_pcl_gaml PRIVATE GAML_VERSION="${PROJECT_VERSION}" GAML_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           GAML_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/pcl_gaml")

# Installed, the module finds the libraries relative to itself (any prefix).
if(IS_ABSOLUTE "${GAML_PYTHON_INSTALL_DIR}")
  set(module_install_dir "${GAML_PYTHON_INSTALL_DIR}/pcl_gaml")
else()
  set(module_install_dir "${CMAKE_INSTALL_PREFIX}/${GAML_PYTHON_INSTALL_DIR}/pcl_gaml")
endif()
file(RELATIVE_PATH lib_from_module "${module_install_dir}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(_pcl_gaml PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                      INSTALL_RPATH "\$ORIGIN/${lib_from_module};${CMAKE_INSTALL_FULL_LIBDIR}")

# The pure-Python layer beside the module (copied again whenever it changes).
configure_file(pcl_gaml/__init__.py ${package_dir}/__init__.py COPYONLY)

install(TARGETS _pcl_gaml LIBRARY DESTINATION ${GAML_PYTHON_INSTALL_DIR}/pcl_gaml)
install(FILES pcl_gaml/__init__.py DESTINATION ${GAML_PYTHON_INSTALL_DIR}/pcl_gaml)
message(STATUS "pcl_gaml: Python module for ${Python3_EXECUTABLE} (${py_version}, pybind11 ${pybind11_VERSION}); "
               "installs to ${GAML_PYTHON_INSTALL_DIR}")
