cmake_minimum_required(VERSION 3.16)
# C is needed because VTK (pulled in by PCL's config) looks for MPI's C bindings.
project(pcl_gaml VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the GoogleTest suites" ON)
option(BUILD_EXAMPLES "Build the example programs" ON)
option(BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(GAML_WITH_TORCH "Build the learned stages (needs LibTorch)" ON)

include(GNUInstallDirs)
include(pcl_gaml/cmake/GamlHelpers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI COMPONENTS C)  # before PCL: VTK::mpi needs it
find_package(PCL 1.12 REQUIRED COMPONENTS common io kdtree search features filters registration sample_consensus)
find_package(Ceres 2.0 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(assimp 5 REQUIRED)  # Debian's config exports assimp::assimp
if(GAML_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()

add_subdirectory(pcl_gaml)
add_subdirectory(filters)
add_subdirectory(registration)
if(GAML_WITH_TORCH)
  add_subdirectory(learn)
  add_subdirectory(pcl_gaml/pipeline)
endif()
add_subdirectory(pcl_gaml/tools)

if(BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

# ---- install + export a CMake package: find_package(pcl_gaml) ----
include(CMakePackageConfigHelpers)
install(EXPORT pcl_gamlTargets NAMESPACE pcl_gaml:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_gaml)
configure_package_config_file(pcl_gaml/cmake/pcl_gamlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_gamlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_gaml)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_gamlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_gamlConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_gamlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_gaml)
install(DIRECTORY share/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pcl_gaml)
