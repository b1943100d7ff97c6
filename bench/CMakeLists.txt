find_package(benchmark REQUIRED)
foreach(name bench_core bench_pcl bench_eval bench_registration)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pcl_symmatch_internal benchmark::benchmark)
endforeach()
# The real benchmark data, read in place when it is there.
target_compile_definitions(bench_registration PRIVATE SYMMATCH_BENCH_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
# Not a Google Benchmark: peak memory is per process, one measurement per run.
add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE pcl_symmatch_internal)
# Not a Google Benchmark: the plain PCL program bench/compare_match.sh times the whole
# pcl_symmatch_match process against.
add_executable(bench_fpfh_match bench_fpfh_match.cpp)
target_link_libraries(bench_fpfh_match PRIVATE ${PCL_LIBRARIES})
