# Every apps/*.cpp is one command-line program, installed beside the library.
file(GLOB SYMMATCH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${SYMMATCH_APP_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pcl_symmatch)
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
