# The dense matrix products, the nearest-row searches, the local support's inner loop and the
# element-wise passes of the soft maps and of batch norm, built for this CPU in a library of
# their own that exports raw-pointer entry points only (kernels/gemm.h says why).
add_library(pcl_symmatch_kernels SHARED kernels/gemm.cpp kernels/support_update.cpp kernels/best_products.cpp
  kernels/softmax_rows.cpp kernels/batch_norm_columns.cpp)
target_include_directories(pcl_symmatch_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcl_symmatch_kernels PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
set_target_properties(pcl_symmatch_kernels PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
if(SYMMATCH_NATIVE)
  target_compile_options(pcl_symmatch_kernels PRIVATE -march=native)
endif()
if(SYMMATCH_BLAS STREQUAL "OpenBLAS")
  find_package(OpenBLAS CONFIG REQUIRED)
  # Only the OpenMP build takes each call's thread count from its caller (gemm.cpp); the
  # pthreads build would run every product on all cores, beside the caller's own threads.
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_INCLUDES ${OpenBLAS_INCLUDE_DIRS})
  set(CMAKE_REQUIRED_LIBRARIES ${OpenBLAS_LIBRARIES})
  check_cxx_source_runs("#include <cblas.h>\nint main () { return openblas_get_parallel () == 2 ? 0 : 1; }"
    SYMMATCH_OPENBLAS_IS_OPENMP)
  unset(CMAKE_REQUIRED_INCLUDES)
  unset(CMAKE_REQUIRED_LIBRARIES)
  if(NOT SYMMATCH_OPENBLAS_IS_OPENMP)
    message(FATAL_ERROR "SYMMATCH_BLAS=OpenBLAS needs OpenBLAS's OpenMP build (Debian: libopenblas-openmp-dev); "
      "${OpenBLAS_LIBRARIES} is another")
  endif()
  target_compile_definitions(pcl_symmatch_kernels PRIVATE SYMMATCH_OPENBLAS)
  target_include_directories(pcl_symmatch_kernels SYSTEM PRIVATE ${OpenBLAS_INCLUDE_DIRS})
  target_link_libraries(pcl_symmatch_kernels PRIVATE ${OpenBLAS_LIBRARIES})
elseif(NOT SYMMATCH_BLAS STREQUAL "Eigen")
  message(FATAL_ERROR "SYMMATCH_BLAS is Eigen or OpenBLAS, not '${SYMMATCH_BLAS}'")
endif()
# GCC 12 reports false maybe-uninitialized warnings inside its own AVX-512 intrinsics headers.
target_compile_options(pcl_symmatch_kernels PRIVATE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# One list per layer, in the order of doc/architecture.md: a layer includes only the ones
# above it.
set(SYMMATCH_COMMON_SOURCES common/atomic_file.cpp common/checksum.cpp common/whole_file.cpp)
set(SYMMATCH_NN_SOURCES nn/layers.cpp nn/soft_map.cpp nn/losses.cpp nn/point_net.cpp nn/principal_frame.cpp nn/local_support.cpp
  nn/input_normalization.cpp)
set(SYMMATCH_MODEL_SOURCES model/embedding_model.cpp model/model_file.cpp model/default_model.cpp)
set(SYMMATCH_FEATURES_SOURCES features/point_types.cpp features/embedding_estimation.cpp
  features/embedding_correspondence_estimation.cpp features/symmetry_estimation.cpp)
set(SYMMATCH_IO_SOURCES io/shape_io.cpp io/reader_support.cpp io/pcd.cpp io/ply.cpp io/obj_off.cpp io/index_map.cpp)
set(SYMMATCH_GEOMETRY_SOURCES geometry/geodesic_distance.cpp geometry/laplace_beltrami.cpp)
set(SYMMATCH_MATCHING_SOURCES matching/nearest_rows.cpp matching/zoomout.cpp)
set(SYMMATCH_DATA_SOURCES data/dataset.cpp data/partial_shape.cpp data/surface_sampling.cpp data/synthetic_figure.cpp)
set(SYMMATCH_VISUALIZATION_SOURCES visualization/svg_plot.cpp visualization/correspondence_colors.cpp)
set(SYMMATCH_EVALUATION_SOURCES evaluation/geodesic_error.cpp evaluation/map_error.cpp evaluation/descriptor_methods.cpp
  evaluation/evaluation.cpp evaluation/evaluation_input.cpp evaluation/rigid_alignment.cpp)
set(SYMMATCH_TRAINING_SOURCES training/augmentation.cpp training/training_shape.cpp
  training/training_pair_sampler.cpp training/training_step.cpp training/validation.cpp training/trainer.cpp
  training/checkpoint.cpp training/training_run.cpp)

add_library(pcl_symmatch SHARED ${SYMMATCH_COMMON_SOURCES} ${SYMMATCH_NN_SOURCES} ${SYMMATCH_MODEL_SOURCES}
  ${SYMMATCH_FEATURES_SOURCES} ${SYMMATCH_IO_SOURCES} ${SYMMATCH_GEOMETRY_SOURCES} ${SYMMATCH_MATCHING_SOURCES}
  ${SYMMATCH_DATA_SOURCES} ${SYMMATCH_VISUALIZATION_SOURCES} ${SYMMATCH_EVALUATION_SOURCES}
  ${SYMMATCH_TRAINING_SOURCES})
add_library(pcl_symmatch::pcl_symmatch ALIAS pcl_symmatch)
target_include_directories(pcl_symmatch PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The private headers (common/, kernels/, */impl/) are included as "layer/name.h" from here.
target_include_directories(pcl_symmatch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcl_symmatch PUBLIC ${PCL_LIBRARIES} Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE pcl_symmatch_kernels)
target_include_directories(pcl_symmatch SYSTEM PRIVATE ${SPECTRA_INCLUDE_DIR})
target_compile_options(pcl_symmatch PRIVATE -Wall -Wextra)
# Eigen's layout of baseline x86-64 and Debian's PCL, for the library and every program that
# links it, whatever their -march (include/pcl/symmatch/eigen_abi.h). A sanitized build keeps
# Eigen's own allocator, which does not trust the sanitizer's malloc, on both sides.
target_compile_definitions(pcl_symmatch PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
if(NOT SYMMATCH_SANITIZE AND NOT SYMMATCH_FUZZ)
  target_compile_definitions(pcl_symmatch PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
set_property(SOURCE model/default_model.cpp PROPERTY COMPILE_DEFINITIONS
  SYMMATCH_MODEL_FROM_LIBDIR=\"${SYMMATCH_MODEL_FROM_LIBDIR}\"
  SYMMATCH_SOURCE_MODEL=\"${SYMMATCH_DEFAULT_MODEL}\"
  SYMMATCH_SYMMETRY_MODEL_FROM_LIBDIR=\"${SYMMATCH_SYMMETRY_MODEL_FROM_LIBDIR}\"
  SYMMATCH_SOURCE_SYMMETRY_MODEL=\"${SYMMATCH_SYMMETRY_MODEL}\")
target_compile_features(pcl_symmatch PUBLIC cxx_std_17)
# $ORIGIN: the installed library finds its kernels library beside it, wherever the prefix is.
set_target_properties(pcl_symmatch PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "$ORIGIN")

# What the project's own programs, tests, benchmarks and fuzz targets may use beyond the
# installed headers: the private headers and the kernels. Not installed.
add_library(pcl_symmatch_internal INTERFACE)
target_include_directories(pcl_symmatch_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcl_symmatch_internal INTERFACE pcl_symmatch pcl_symmatch_kernels)
