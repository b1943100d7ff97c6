find_package(GTest REQUIRED)
include(GoogleTest)

# The suites of the readers, the numeric core and the estimators: what scripts/test.sh runs
# under the sanitizers (the rest, the programs' suites, would take it past half an hour).
set(SYMMATCH_SANITIZE_CI_SUITES test_checksum test_command_line test_gemm test_softmax_rows test_batch_norm_columns
  test_whole_file test_shape_io test_pcd
  test_ply test_obj_off test_index_map test_correspondence_colors test_model_file test_dataset test_layers
  test_losses test_soft_map test_point_net test_principal_frame test_local_support test_training_step test_trainer test_embedding_model
  test_embedding_estimation test_embedding_correspondence_estimation)

# One gtest suite per file, folder by folder as src/ is laid out (test/<layer>/test_<name>.cpp);
# apps/ holds the suites of the programs. Each links the library and what support/ (the
# suites' helpers) and the private headers need.
set(SYMMATCH_TEST_SUITES
  common/test_checksum common/test_whole_file common/test_file_extension kernels/test_gemm kernels/test_best_products
  kernels/test_softmax_rows kernels/test_batch_norm_columns
  nn/test_layers nn/test_soft_map nn/test_losses nn/test_point_net nn/test_principal_frame nn/test_local_support
  model/test_embedding_model model/test_model_file
  features/test_point_types features/test_embedding_estimation features/test_embedding_correspondence_estimation
  io/test_shape_io io/test_pcd io/test_ply io/test_obj_off io/test_index_map
  geometry/test_geodesic_distance geometry/test_laplace_beltrami
  matching/test_nearest_rows matching/test_zoomout
  data/test_dataset data/test_partial_shape data/test_surface_sampling data/test_synthetic_figure
  visualization/test_svg_plot visualization/test_correspondence_colors
  evaluation/test_geodesic_error evaluation/test_map_error evaluation/test_evaluation
  evaluation/test_partial_evaluation evaluation/test_rigid_alignment
  training/test_augmentation training/test_training_shape training/test_training_pair_sampler
  training/test_training_step training/test_trainer training/test_training_run
  apps/test_command_line apps/test_apps apps/test_eval_app apps/test_train_app apps/test_bad_input_sweep)
foreach(suite ${SYMMATCH_TEST_SUITES})
  get_filename_component(name ${suite} NAME)
  add_executable(${name} ${suite}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # The real benchmark data, read in place when it is there (support/benchmark_data.h).
  target_compile_definitions(${name} PRIVATE SYMMATCH_TEST_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
  target_link_libraries(${name} PRIVATE pcl_symmatch_internal GTest::gtest GTest::gtest_main)
  set(labels "")
  if(name IN_LIST SYMMATCH_SANITIZE_CI_SUITES)
    set(labels sanitize_ci)
    add_dependencies(sanitize_ci ${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600 LABELS "${labels}")
endforeach()
# test_gemm checks that the products are computed by the backend the build chose.
target_compile_definitions(test_gemm PRIVATE SYMMATCH_BLAS="${SYMMATCH_BLAS}")
# test_model_file writes every shipped model back and compares the bytes.
target_compile_definitions(test_model_file PRIVATE SYMMATCH_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
# The programs' own library (apps/support/).
target_link_libraries(test_command_line PRIVATE pcl_symmatch_programs)

# Downstream test: install the package and build a consumer with find_package(pcl_symmatch),
# for the build machine's CPU: the package must keep Eigen's layout the library's even then.
set(consumer_flags "-march=native")
if(SYMMATCH_SANITIZE)
  string(APPEND consumer_flags " -fsanitize=address,undefined")
endif()
add_test(NAME downstream_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_downstream_test.sh
          ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/downstream_work "${consumer_flags}")
# ctest doesn't build: report "Not Run" instead of an install error when the library is missing.
set_tests_properties(downstream_find_package PROPERTIES
  REQUIRED_FILES $<TARGET_FILE:pcl_symmatch> TIMEOUT 600)

# Every public header that brings in Eigen refuses a compile whose Eigen layout differs from
# the library's (include/pcl/symmatch/eigen_abi.h): all of them, being all that is installed.
file(GLOB_RECURSE SYMMATCH_PUBLIC_HEADERS RELATIVE ${CMAKE_SOURCE_DIR}/include CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/include/pcl/symmatch/*.h)
add_test(NAME eigen_abi_guard
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eigen_abi_guard.sh ${CMAKE_CXX_COMPILER}
          "${CMAKE_SOURCE_DIR}/include;${PCL_INCLUDE_DIRS};${EIGEN3_INCLUDE_DIRS}" ${SYMMATCH_PUBLIC_HEADERS})
# The longest test, one compiler at a time: a high cost starts it first, beside the others,
# instead of last and alone.
set_tests_properties(eigen_abi_guard PROPERTIES TIMEOUT 600 COST 1000)

# The layers of doc/architecture.md: what each includes, the document's table, file sizes.
add_test(NAME architecture_check
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture_check.cmake)

# Command-line programs: bad input gives one line of error and a non-zero exit.
function(symmatch_expect_failure name expected)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh "${expected}" ${ARGN})
endfunction()
symmatch_expect_failure(train_synthetic_unknown_flag "unknown option"
  $<TARGET_FILE:pcl_symmatch_train_synthetic> -bogus 1 out.model)
symmatch_expect_failure(train_synthetic_bad_value "bad option value"
  $<TARGET_FILE:pcl_symmatch_train_synthetic> -points 3 out.model)
symmatch_expect_failure(train_synthetic_no_output "expected one output model path"
  $<TARGET_FILE:pcl_symmatch_train_synthetic>)
symmatch_expect_failure(train_synthetic_unwritable "No such file"
  $<TARGET_FILE:pcl_symmatch_train_synthetic> -iterations 1 -pairs 2 -points 64 -pool 200
  ${CMAKE_CURRENT_BINARY_DIR}/no/such/dir/out.model)
symmatch_expect_failure(train_turn_without_principal_frame "-turn teaches a choice among the turns of the principal frame"
  $<TARGET_FILE:pcl_symmatch_train> -turn 1 out.model)
symmatch_expect_failure(match_bad_zoomout_k1 "-zoomout_k1 (5) must be at least -zoomout_k0 (20)"
  $<TARGET_FILE:pcl_symmatch_match> -zoomout -zoomout_k1 5 a.ply b.ply)
symmatch_expect_failure(match_no_match_and_max_distance "-no_match sets the largest descriptor distance"
  $<TARGET_FILE:pcl_symmatch_match> -no_match -max_distance 0.3 a.ply b.ply)
symmatch_expect_failure(symmetry_no_match_and_max_distance "-no_match sets the largest descriptor distance"
  $<TARGET_FILE:pcl_symmatch_symmetry> -no_match -max_distance 0.3 a.ply)
symmatch_expect_failure(eval_bad_rotate "-rotate must be none, yaw or so3, not 'roll'"
  $<TARGET_FILE:pcl_symmatch_eval> -rotate roll)
symmatch_expect_failure(eval_bad_partial "-partial must be none, cuts, two_cuts or holes, not 'slices'"
  $<TARGET_FILE:pcl_symmatch_eval> -partial slices)
symmatch_expect_failure(eval_partial_symmetry_targets "a symmetry map's target is its source's mirror image"
  $<TARGET_FILE:pcl_symmatch_eval> -task symmetry -partial cuts -partial_targets)
symmatch_expect_failure(eval_density_without_resample "-density needs -resample N"
  $<TARGET_FILE:pcl_symmatch_eval> -density uneven)
symmatch_expect_failure(symmetry_bad_zoomout_step "-zoomout_step must be at least 1"
  $<TARGET_FILE:pcl_symmatch_symmetry> -zoomout -zoomout_step 0 a.ply)

# test_apps runs the programs themselves, on synthetic figures: the tests that measure their
# maps name the model that knows those figures, whichever model is the default.
target_compile_definitions(test_apps PRIVATE
  SYNTHETIC_MODEL="${CMAKE_SOURCE_DIR}/models/synthetic_sup.model"
  MATCH_APP="$<TARGET_FILE:pcl_symmatch_match>"
  SYMMETRY_APP="$<TARGET_FILE:pcl_symmatch_symmetry>"
  FIGURE_APP="$<TARGET_FILE:pcl_symmatch_figure>")
add_dependencies(test_apps pcl_symmatch_match pcl_symmatch_symmetry pcl_symmatch_figure)

# test_eval_app runs the evaluation on datasets it writes, and on the benchmark when present.
target_compile_definitions(test_eval_app PRIVATE EVAL_APP="$<TARGET_FILE:pcl_symmatch_eval>")
add_dependencies(test_eval_app pcl_symmatch_eval)

# test_train_app runs the training program on datasets it writes.
target_compile_definitions(test_train_app PRIVATE TRAIN_APP="$<TARGET_FILE:pcl_symmatch_train>")
add_dependencies(test_train_app pcl_symmatch_train)

# test_bad_input_sweep runs every program against every kind of bad input.
target_compile_definitions(test_bad_input_sweep PRIVATE
  MATCH_APP="$<TARGET_FILE:pcl_symmatch_match>"
  SYMMETRY_APP="$<TARGET_FILE:pcl_symmatch_symmetry>"
  FIGURE_APP="$<TARGET_FILE:pcl_symmatch_figure>"
  EVAL_APP="$<TARGET_FILE:pcl_symmatch_eval>"
  TRAIN_APP="$<TARGET_FILE:pcl_symmatch_train>"
  TRAIN_SYNTHETIC_APP="$<TARGET_FILE:pcl_symmatch_train_synthetic>")
add_dependencies(test_bad_input_sweep pcl_symmatch_match pcl_symmatch_symmetry pcl_symmatch_figure
  pcl_symmatch_eval pcl_symmatch_train pcl_symmatch_train_synthetic)
