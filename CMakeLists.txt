cmake_minimum_required(VERSION 3.16)
# C is enabled because PCL's CMake config pulls in VTK, whose MPI dependency needs it.
project(pcl_symmatch VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SYMMATCH_NATIVE "Compile the matrix products for the build machine's CPU (-march=native)" ON)
set(SYMMATCH_BLAS "Eigen" CACHE STRING
  "Who computes the dense matrix products: Eigen (built in) or OpenBLAS (its OpenMP build; doc/benchmarks.md)")
set_property(CACHE SYMMATCH_BLAS PROPERTY STRINGS Eigen OpenBLAS)
option(SYMMATCH_BUILD_TESTS "Build the gtest suites" ON)
option(SYMMATCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SYMMATCH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SYMMATCH_FUZZ "Build the fuzz targets as libFuzzer programs (clang; implies SYMMATCH_SANITIZE)" OFF)
if(SYMMATCH_SANITIZE OR SYMMATCH_FUZZ)
  # Every report is an error: a test that trips a sanitizer fails instead of printing on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# The part of the suite scripts/test.sh runs in the sanitizer build (doc/robustness.md): the
# suites and fuzz replays that depend on this target carry the ctest label sanitize_ci.
add_custom_target(sanitize_ci)
if(SYMMATCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SYMMATCH_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++ (scripts/fuzz.sh does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  # The libFuzzer convention: checksums are not verified, so the fuzzer reaches the checks behind them.
  add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endif()

find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features registration io filters)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Spectra (Debian libspectra-dev): header-only Lanczos eigensolver, used by src/ only.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h)
if(NOT SPECTRA_INCLUDE_DIR)
  message(FATAL_ERROR "Spectra not found (Debian: libspectra-dev; scripts/install_deps.sh installs it)")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The models the apps use by default, one for matching and one for symmetry maps (today the
# same model; models/README.md says which data trained them).
set(SYMMATCH_DEFAULT_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/models/faust_r_sup_likelihood_mirror_principal_partial_local_turn.model)
set(SYMMATCH_SYMMETRY_MODEL ${SYMMATCH_DEFAULT_MODEL})
set(SYMMATCH_MODEL_DIR ${CMAKE_INSTALL_DATADIR}/pcl_symmatch/models)
# Installs source as the model called name and sets from_libdir_var to its path relative to
# the installed library, which is how the library finds it.
function(symmatch_install_model source name from_libdir_var)
  install(FILES ${source} DESTINATION ${SYMMATCH_MODEL_DIR} RENAME ${name})
  file(RELATIVE_PATH from_libdir ${CMAKE_INSTALL_FULL_LIBDIR}
    ${CMAKE_INSTALL_FULL_DATADIR}/pcl_symmatch/models/${name})
  set(${from_libdir_var} ${from_libdir} PARENT_SCOPE)
endfunction()
symmatch_install_model(${SYMMATCH_DEFAULT_MODEL} default.model SYMMATCH_MODEL_FROM_LIBDIR)
symmatch_install_model(${SYMMATCH_SYMMETRY_MODEL} symmetry.model SYMMATCH_SYMMETRY_MODEL_FROM_LIBDIR)

# The libraries: src/CMakeLists.txt lists their sources, folder by folder (doc/architecture.md).
add_subdirectory(src)

install(TARGETS pcl_symmatch pcl_symmatch_kernels EXPORT pcl_symmatchTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Beside the two defaults: the default before local support, the one before partial training
# (whole bodies in any frame), the two defaults for upright bodies before the principal frame,
# the models trained with the paper's L_NN, the two trained without symmetry ground truth
# (table 1's unsup, and the one whose mirror images take their truth from the shapes'
# geometry), the one trained on turned bodies (SCAPE-A) and the one trained on FAUST-R and
# SCAPE-A together (its second stage; the first is in models/ as the second's start).
install(FILES models/faust_r_sup_likelihood_mirror_principal_partial_turn.model
  models/faust_r_sup_likelihood_mirror_principal.model
  models/faust_r_sup_likelihood.model models/faust_r_sup_likelihood_mirror.model models/faust_r_sup.model
  models/faust_r_sup_mirror.model models/faust_r_unsup.model models/faust_r_unsup_likelihood_mirror_nearest.model
  models/scape_a_nn_rot.model models/faust_r_scape_a_nn_likelihood_mirror_nearest_principal_partial_local_turn.model
  DESTINATION ${SYMMATCH_MODEL_DIR})
set(SYMMATCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_symmatch)
install(EXPORT pcl_symmatchTargets NAMESPACE pcl_symmatch:: DESTINATION ${SYMMATCH_CMAKE_DIR})
configure_package_config_file(cmake/pcl_symmatchConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_symmatchConfig.cmake INSTALL_DESTINATION ${SYMMATCH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_symmatchConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_symmatchConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_symmatchConfigVersion.cmake DESTINATION ${SYMMATCH_CMAKE_DIR})

add_subdirectory(apps)

if(SYMMATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(SYMMATCH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
