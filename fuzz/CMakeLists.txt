# Fuzz targets for every reader of outside data. Each defines LLVMFuzzerTestOneInput: with
# SYMMATCH_FUZZ (clang) it is a libFuzzer program (scripts/fuzz.sh runs them); otherwise it
# is linked with replay_main.cpp, and ctest replays the seed corpus and every input in
# regressions/<target>/ (inputs that once broke a reader) through it.
set(SYMMATCH_FUZZ_TARGETS model_file checkpoint vts shape_pcd shape_ply shape_obj shape_off)

function(symmatch_fuzz_target name source)
  if(SYMMATCH_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} ${source} replay_main.cpp)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE pcl_symmatch_internal)
  target_compile_definitions(fuzz_${name} PRIVATE ${ARGN})
endfunction()

symmatch_fuzz_target(model_file fuzz_model_file.cpp)
symmatch_fuzz_target(checkpoint fuzz_checkpoint.cpp)
symmatch_fuzz_target(vts fuzz_vts.cpp)
foreach(format pcd ply obj off)
  symmatch_fuzz_target(shape_${format} fuzz_shape.cpp "SHAPE_EXTENSION=\".${format}\"")
endforeach()

add_executable(fuzz_make_corpus make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE pcl_symmatch_internal)

if(SYMMATCH_BUILD_TESTS AND NOT SYMMATCH_FUZZ)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
  add_test(NAME fuzz_make_corpus COMMAND fuzz_make_corpus ${corpus})
  set_tests_properties(fuzz_make_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus LABELS sanitize_ci)
  add_dependencies(sanitize_ci fuzz_make_corpus)
  foreach(target ${SYMMATCH_FUZZ_TARGETS})
    set(inputs ${corpus}/${target})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    endif()
    add_test(NAME fuzz_replay_${target} COMMAND fuzz_${target} ${inputs})
    set_tests_properties(fuzz_replay_${target} PROPERTIES FIXTURES_REQUIRED fuzz_corpus TIMEOUT 300 LABELS sanitize_ci)
    add_dependencies(sanitize_ci fuzz_${target})
  endforeach()
endif()
