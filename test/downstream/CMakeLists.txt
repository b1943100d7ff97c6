# A minimal downstream consumer of the installed pcl_symmatch package.
cmake_minimum_required(VERSION 3.16)
# C is needed: PCL's config finds VTK, whose config finds MPI for C.
project(consumer C CXX)

find_package(pcl_symmatch REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pcl_symmatch::pcl_symmatch)
