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
option(GAML_PYTHON "Build the Python module pcl_gaml where pybind11 is found (needs LibTorch)" ON)
option(GAML_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; a build dir of its own: scripts/fuzz)" OFF)
option(GAML_SANITIZE "Instrument everything with ASan + UBSan (a build dir of its own: scripts/test --sanitize)" OFF)

if(GAML_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GAML_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  # Every library is instrumented for coverage and checked by ASan + UBSan; a UBSan report aborts.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GAML_SANITIZE)
  if(GAML_FUZZ)
    message(FATAL_ERROR "GAML_SANITIZE and GAML_FUZZ both instrument the build: pick one")
  endif()
  # GCC or clang. Our libraries, tools and tests are checked; LibTorch, OpenMP, VTK and Python
  # are not instrumented (their leaks: tests/sanitize/lsan.supp). A UBSan report aborts.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
  # Under __SANITIZE_ADDRESS__ Eigen stops trusting malloc's 16-byte alignment and frees with
  # its own offset scheme, while the uninstrumented PCL still allocates with plain malloc: an
  # Eigen vector PCL made and our code frees (pcl::FPFHEstimation's) is a false
  # heap-buffer-overflow. Both sides as in the normal build:
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

include(GNUInstallDirs)
include(pcl_gaml/cmake/GamlHelpers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI COMPONENTS C)  # before PCL: VTK::mpi needs it
find_package(PCL 1.12 REQUIRED COMPONENTS common io kdtree search features filters registration sample_consensus segmentation)
find_package(Ceres 2.0 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(assimp 5 REQUIRED)  # Debian's config exports assimp::assimp
if(GAML_WITH_TORCH)
  find_package(Torch REQUIRED)
  find_package(dnnl 2 REQUIRED)  # oneDNN, the one LibTorch links (Debian's libdnnl-dev)
endif()
if(GAML_PYTHON AND GAML_WITH_TORCH)
  # Debian's interpreter, the one python3-numpy and python3-pytest serve (a pyenv or venv python3
  # earlier in PATH has neither). -DPython3_EXECUTABLE=... picks another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(NOT pybind11_FOUND)
    message(STATUS "pcl_gaml: the Python module is not built: pybind11 or the Python 3 headers were not found "
                   "(Debian: pybind11-dev python3-dev; scripts/setup installs them)")
  endif()
endif()

add_subdirectory(pcl_gaml)
add_subdirectory(filters)
add_subdirectory(registration)
if(GAML_WITH_TORCH)
  add_subdirectory(learn)
  add_subdirectory(pcl_gaml/pipeline)
endif()
add_subdirectory(pcl_gaml/tools)
if(pybind11_FOUND AND TARGET pcl_gaml_pipeline)
  add_subdirectory(pcl_gaml/python)
endif()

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

if(GAML_FUZZ)
  add_subdirectory(tests/fuzz)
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
