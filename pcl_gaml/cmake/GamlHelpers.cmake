# gaml_add_library(<name> SOURCES ... [PUBLIC ...] [PRIVATE ...])
# One library per module. Headers live in <module>/include/pcl_gaml/..., so users
# write #include <pcl_gaml/filters/rgbd_to_cloud.h> in the build tree and after install.
set(GAML_WARNINGS -Wall -Wextra -Wpedantic)

set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

function(gaml_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(pcl_gaml::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_options(${name} PRIVATE ${GAML_WARNINGS})
  # $ORIGIN first: an installed library finds its siblings wherever the prefix is (the Python
  # module loads pcl_gaml_pipeline, which needs pcl_gaml_registration, from any site-packages).
  set_target_properties(${name} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                        INSTALL_RPATH "\$ORIGIN;${CMAKE_INSTALL_RPATH}")
  install(TARGETS ${name} EXPORT pcl_gamlTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# gaml_add_test(<name> SOURCES ... LIBS ...): one GoogleTest binary, registered with ctest.
function(gaml_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${GAML_WARNINGS})
  target_compile_definitions(${name} PRIVATE GAML_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
  # The gaml tool's OpenMP wait policy (pcl_gaml/tools/openmp_wait_policy.cpp), given by the
  # environment here rather than by a restart of every test process; the commands the tests
  # run inherit it.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endfunction()

# gaml_add_benchmark(<name> SOURCES ... LIBS ...): a Google Benchmark binary (not a test).
function(gaml_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark gaml_passive_openmp)
  target_compile_options(${name} PRIVATE ${GAML_WARNINGS})
endfunction()
