# What the programs share (support/): argument checking, options, progress and outputs.
add_library(pcl_symmatch_programs STATIC support/command_line.cpp support/inputs.cpp support/options.cpp
  support/outputs.cpp support/zoomout_refinement.cpp)
target_include_directories(pcl_symmatch_programs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcl_symmatch_programs PUBLIC pcl_symmatch_internal)

# The command-line programs, installed beside the library.
set(SYMMATCH_PROGRAMS pcl_symmatch_match pcl_symmatch_symmetry pcl_symmatch_figure pcl_symmatch_eval
  pcl_symmatch_train pcl_symmatch_train_synthetic)
foreach(name ${SYMMATCH_PROGRAMS})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pcl_symmatch_programs)
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# Data-parallel training under mpirun (doc/training.md); without MPI the program trains in
# one process, as it also does when started without mpirun.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(pcl_symmatch_train PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pcl_symmatch_train PRIVATE SYMMATCH_WITH_MPI)
endif()
