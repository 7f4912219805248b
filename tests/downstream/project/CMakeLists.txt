# A project outside the pcl_gaml tree: what a user writes after `cmake --install`.
cmake_minimum_required(VERSION 3.16)
project(gaml_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pcl_gaml REQUIRED)

add_executable(downstream_pose main.cpp)
target_link_libraries(downstream_pose PRIVATE pcl_gaml::pcl_gaml_registration pcl_gaml::pcl_gaml_core)
target_compile_options(downstream_pose PRIVATE -Wall -Wextra -Wpedantic -Werror)
