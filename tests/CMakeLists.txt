# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest QUIET)
if(NOT GTest_FOUND AND NOT GTEST_FOUND)
  message(FATAL_ERROR "reid: the tests need GoogleTest, not found. Install it (sudo apt-get install libgtest-dev "
                      "libgmock-dev), set GTest_DIR / CMAKE_PREFIX_PATH, or configure with -DREID_BUILD_TESTS=OFF.")
endif()
include(GoogleTest)

# reid_test(name SOURCES a.cpp ... LIBS target ... [LABELS l ...]): one GoogleTest program, tests
# discovered by CTest (label "unit" unless told).
function(reid_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} reid_warnings GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE REID_DATA_DIR="${REID_DATA_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT "REID_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}"
                       LABELS "${T_LABELS}")
endfunction()

# Pure core (Eigen only).
reid_test(test_core SOURCES test_core.cpp test_matching.cpp test_eval.cpp test_synth.cpp test_io.cpp test_demo.cpp test_tracker.cpp
          test_skeleton_descriptor.cpp test_learned_metric.cpp test_pcm_body.cpp test_pcm_registration.cpp test_frame_cloud.cpp test_pcm_eval.cpp LIBS reid::reid)
# OpenCV and FLANN adapters, checked against the references (only with their components).
if(TARGET reid::opencv)
  reid_test(test_opencv SOURCES test_sift.cpp test_orb.cpp test_freak_orb.cpp test_plot.cpp test_alloc_descriptors.cpp test_datasets.cpp
            test_surf_brief.cpp test_invariance.cpp
            test_datasets_rgbd.cpp test_crops.cpp test_face_filter.cpp LIBS reid::opencv)
endif()
# PCL adapter, the RGB-D dataset kinds (frames needs OpenCV's codecs) and PCL as the oracle of the PCM
# registration (pcl::VoxelGrid, MovingLeastSquares, IterativeClosestPoint: modules the component does not
# need, found here only), and of the 3D descriptors (pcl_features). test_pcl.cpp holds the readers and PCM
# oracles; each 3D-descriptor family has its own TU beside it.
if(TARGET reid::pcl AND TARGET reid::opencv)
  set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)  # as for the component (top-level CMakeLists.txt)
  find_package(PCL 1.13 QUIET COMPONENTS common io kdtree search filters registration surface features)
  unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)
  reid_test(test_pcl SOURCES test_pcl.cpp test_shot.cpp test_pfh.cpp test_pcm_ground_pcl.cpp test_face_filter_pcl.cpp LIBS reid::pcl reid::opencv pcl_kdtree pcl_search
            pcl_filters pcl_registration pcl_surface pcl_features)
  # g++ 12 -O2 flags PCL 1.13's own SVD step (transformation_estimation_svd.hpp) with -Warray-bounds.
  target_compile_options(test_pcl PRIVATE -Wno-array-bounds)
  # Under AddressSanitizer Eigen stops trusting malloc's 16-byte alignment (__SANITIZE_ADDRESS__) and
  # pads its blocks, while Debian's PCL libraries were built without it: a pcl::PointCloud allocated in
  # libpcl and freed here (Eigen::aligned_allocator) then reads the padding that is not there. Tell
  # Eigen what PCL assumed (glibc's malloc is 16-byte aligned on x86-64), only in sanitizer builds.
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    target_compile_definitions(test_pcl PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()
# The SIFT-keypoint baseline (ratio-test gallery, OpenCV's SIFT detector) and the depth -> cloud path
# on real 16-bit depth: a small program of its own, so these build without the big test binaries.
if(TARGET reid::opencv)
  reid_test(test_keypoint_baseline SOURCES test_ratio_test_gallery.cpp test_sift_detector.cpp test_uva_cloud.cpp
            LIBS reid::opencv)
endif()
if(TARGET reid::flann AND TARGET reid::opencv)
  reid_test(test_flann SOURCES
            test_flann.cpp
            test_flann_gallery_files.cpp
            LIBS reid::flann reid::opencv)
endif()
# The benchmark fixture (reid/bench/): its own small program, since it links Google Benchmark.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  reid_test(test_bench SOURCES test_bench.cpp LIBS reid::reid benchmark::benchmark)
endif()

# Downstream use (tests/consumer/run_consumer.cmake says what each scenario proves): the package from an
# installed tree, component by component; FLANN found only through the package config; clear messages
# for a component that was not installed and for a missing FLANN; add_subdirectory installs nothing.
# They configure, build and install small projects (-j2): label "consumer", skipped by the sanitizer gates.
set(reid_consumer_scenarios
    installed_components=installed_package_provides_core_opencv_flann_and_both
    flann_only_via_package=flann_include_dir_comes_from_package_config
    missing_component=component_not_installed_names_the_option
    missing_flann_hint=missing_flann_names_debian_packages_and_option
    missing_test_deps=missing_gtest_or_benchmark_names_package_and_option
    subdirectory=subproject_installs_nothing_of_reid)
foreach(entry ${reid_consumer_scenarios})
  string(REPLACE "=" ";" kv "${entry}")
  list(GET kv 0 scenario)
  list(GET kv 1 name)
  if(scenario MATCHES "installed_components|missing_flann_hint" AND NOT (REID_INSTALL AND TARGET reid::opencv AND TARGET reid::flann))
    continue()  # they install this build: needs REID_INSTALL and both components
  endif()
  if(scenario MATCHES "flann_only|missing_flann|subdirectory" AND NOT TARGET reid::flann)
    continue()
  endif()
  add_test(NAME consumer.${name}
           COMMAND ${CMAKE_COMMAND} -DSCENARIO=${scenario} -DREID_SOURCE=${PROJECT_SOURCE_DIR} -DREID_BUILD=${PROJECT_BINARY_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer/${scenario} -DCXX=${CMAKE_CXX_COMPILER}
                   -DSYSTEM_FLANN_INCLUDE=${REID_FLANN_INCLUDE_DIR} -DSYSTEM_LZ4_INCLUDE=${REID_LZ4_INCLUDE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(consumer.${name} PROPERTIES TIMEOUT 900 LABELS consumer RUN_SERIAL ON)
endforeach()

# Compile-fail tests: each file must be rejected with its reid: message (static_assert).
set(reid_compile_fail
    "hamming_on_float=reid: Hamming distance needs a binary"
    "euclidean_on_binary=reid: Euclidean distance needs a real"
    "descriptor_without_value_type=reid: a descriptor policy needs `using value_type"
    "descriptor_without_dims=reid: a descriptor policy needs `static constexpr int dims"
    "descriptor_without_call=reid: a descriptor policy needs `bool operator\\(\\)"
    "bad_distance=reid: a distance policy needs value_type"
    "bad_joint_policy=reid: a joint policy needs"
    "bad_keypoint_source=reid: the keypoint source needs"
    "bad_aggregator=reid: an aggregator needs"
    "no_default_distance=reid: no default distance for this descriptor element type"
    "mixed_joint_sets=reid: signatures of different joint sets cannot be compared"
    "skeleton_of_non_joint_set=reid: not a joint set"
    "descriptor_dynamic_dims_without_runtime_dims=reid: a descriptor policy with `dims = -1` needs `int runtime_dims"
    "double_descriptor_default_distance=reid: no default distance for this descriptor element type"
    "descriptor_without_value_type_default_distance=reid: a descriptor policy needs `using value_type"
    "joint_set_missing_member=reid: a joint set needs `static constexpr std::array<int, kCount> kSymmetric`")
set(reid_cf_flags -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include -isystem ${EIGEN3_INCLUDE_DIR})
string(JOIN " " reid_cf_flags_str ${reid_cf_flags})
foreach(entry ${reid_compile_fail})
  string(FIND "${entry}" "=" eq)
  string(SUBSTRING "${entry}" 0 ${eq} name)
  math(EXPR eq "${eq} + 1")
  string(SUBSTRING "${entry}" ${eq} -1 regex)
  add_test(NAME compile_fail.${name}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DFLAGS=${reid_cf_flags_str}" "-DREGEX=${regex}"
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${name}.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/check.cmake)
  set_tests_properties(compile_fail.${name} PROPERTIES LABELS compile_fail)
endforeach()
# The control case: the same shared header and well-formed policies compile.
add_test(NAME compile_fail.control_pipeline_compiles
         COMMAND ${CMAKE_CXX_COMPILER} ${reid_cf_flags} ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/control_pipeline_compiles.cpp)
set_tests_properties(compile_fail.control_pipeline_compiles PROPERTIES LABELS compile_fail)

# Header hygiene: every public header compiles on its own (included twice, for the guard), and
# the core headers compile with Eigen alone (only reid/opencv/* may include OpenCV, only
# reid/flann/* FLANN). The layers of ../shared/DESIGN.md between reid's own folders are checked by
# scripts/check_layers.cmake (the rank table lives there), below.
# With REID_HEADER_CHECK OFF the targets stay defined (their compile commands feed clang-tidy) but are
# not built by default.
set(reid_hc_all)
if(NOT REID_HEADER_CHECK)
  set(reid_hc_all EXCLUDE_FROM_ALL)
endif()
file(GLOB_RECURSE reid_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/reid/*.hpp)
set(reid_hc_core)
set(reid_hc_opencv)
set(reid_hc_flann)
set(reid_hc_pcl)
set(reid_hc_bench)
set(reid_tidy_core)
set(reid_tidy_opencv)
set(reid_tidy_flann)
set(reid_tidy_pcl)
set(reid_tidy_bench)
foreach(h ${reid_headers})
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
  set(content "#include \"${h}\"\n#include \"${h}\"\n")
  set(old "")
  if(EXISTS ${src})
    file(READ ${src} old)
  endif()
  if(NOT old STREQUAL content)  # rewrite only on change (no rebuild); CMake 3.16 has no file(CONFIGURE)
    file(WRITE ${src} "${content}")
  endif()
  if(h MATCHES "^reid/pcl/|^reid/reid_pcl|^reid/datasets/pcd\\.hpp")
    list(APPEND reid_hc_pcl ${src})
    list(APPEND reid_tidy_pcl ${h})
  elseif(h MATCHES "^reid/opencv/|^reid/reid_opencv|^reid/datasets/(crops|frames|biwi|iaslab|detail/rgbd_id)\\.hpp")
    list(APPEND reid_hc_opencv ${src})
    list(APPEND reid_tidy_opencv ${h})
  elseif(h MATCHES "^reid/flann/|^reid/reid_flann|^reid/io/flann_gallery_file\\.hpp")
    list(APPEND reid_hc_flann ${src})
    list(APPEND reid_tidy_flann ${h})
  elseif(h MATCHES "^reid/bench/")
    list(APPEND reid_hc_bench ${src})
    list(APPEND reid_tidy_bench ${h})
  else()
    list(APPEND reid_hc_core ${src})
    list(APPEND reid_tidy_core ${h})
  endif()
endforeach()
# clang-tidy units (scripts/clang_tidy.sh): the headers of each group above, a few dozen per unit, so
# that every header is analysed once and a shared header (Eigen, OpenCV, PCL, reid's core) is not parsed
# and checked again for each header that includes it. Compiling each header alone stays the job of the
# header-check targets above; the tidy units only feed compile_commands.json, never the build.
set(reid_tidy_chunk 24)
file(GLOB reid_tidy_stale ${CMAKE_CURRENT_BINARY_DIR}/tidy/*.cpp)
foreach(group core opencv flann pcl bench)
  set(units)
  set(content "")
  set(n 0)
  set(k 0)
  foreach(h ${reid_tidy_${group}} END)
    if(h STREQUAL "END" OR n EQUAL reid_tidy_chunk)
      if(n GREATER 0)
        set(src ${CMAKE_CURRENT_BINARY_DIR}/tidy/${group}_${k}.cpp)
        set(old "")
        if(EXISTS ${src})
          file(READ ${src} old)
        endif()
        if(NOT old STREQUAL content)
          file(WRITE ${src} "${content}")
        endif()
        list(APPEND units ${src})
        list(REMOVE_ITEM reid_tidy_stale ${src})
        math(EXPR k "${k} + 1")
      endif()
      set(content "")
      set(n 0)
    endif()
    if(NOT h STREQUAL "END")
      string(APPEND content "#include \"${h}\"\n")
      math(EXPR n "${n} + 1")
    endif()
  endforeach()
  set(reid_tidy_units_${group} ${units})
endforeach()
if(reid_tidy_stale)
  file(REMOVE ${reid_tidy_stale})  # units of a group that shrank
endif()
add_library(reid_tidy_core OBJECT EXCLUDE_FROM_ALL ${reid_tidy_units_core})
target_link_libraries(reid_tidy_core PRIVATE reid::reid reid_warnings)
if(reid_tidy_units_opencv AND TARGET reid::opencv)
  add_library(reid_tidy_opencv OBJECT EXCLUDE_FROM_ALL ${reid_tidy_units_opencv})
  target_link_libraries(reid_tidy_opencv PRIVATE reid::opencv reid_warnings)
endif()
if(reid_tidy_units_flann AND TARGET reid::flann AND TARGET reid::opencv)
  add_library(reid_tidy_flann OBJECT EXCLUDE_FROM_ALL ${reid_tidy_units_flann})
  target_link_libraries(reid_tidy_flann PRIVATE reid::flann reid::opencv reid_warnings)
endif()
if(reid_tidy_units_pcl AND TARGET reid::pcl)
  add_library(reid_tidy_pcl OBJECT EXCLUDE_FROM_ALL ${reid_tidy_units_pcl})
  target_link_libraries(reid_tidy_pcl PRIVATE reid::pcl reid_warnings)
endif()
if(reid_tidy_units_bench AND TARGET benchmark::benchmark)
  add_library(reid_tidy_bench OBJECT EXCLUDE_FROM_ALL ${reid_tidy_units_bench})
  target_link_libraries(reid_tidy_bench PRIVATE reid::reid benchmark::benchmark reid_warnings)
endif()

add_library(reid_header_check_core OBJECT ${reid_hc_all} ${reid_hc_core})
target_link_libraries(reid_header_check_core PRIVATE reid::reid reid_warnings)
if(reid_hc_opencv AND TARGET reid::opencv)
  add_library(reid_header_check_opencv OBJECT ${reid_hc_all} ${reid_hc_opencv})
  target_link_libraries(reid_header_check_opencv PRIVATE reid::opencv reid_warnings)
endif()
if(reid_hc_flann AND TARGET reid::flann AND TARGET reid::opencv)
  add_library(reid_header_check_flann OBJECT ${reid_hc_all} ${reid_hc_flann})
  target_link_libraries(reid_header_check_flann PRIVATE reid::flann reid::opencv reid_warnings)
endif()

if(reid_hc_bench AND TARGET benchmark::benchmark)
  add_library(reid_header_check_bench OBJECT ${reid_hc_all} ${reid_hc_bench})
  target_link_libraries(reid_header_check_bench PRIVATE reid::reid benchmark::benchmark reid_warnings)
endif()
if(reid_hc_pcl AND TARGET reid::pcl)
  add_library(reid_header_check_pcl OBJECT ${reid_hc_all} ${reid_hc_pcl})
  target_link_libraries(reid_header_check_pcl PRIVATE reid::pcl reid_warnings)
endif()

# Layers: the real tree must hold the table; each fixture of tests/layers/ must be caught with its message.
set(reid_check_layers ${PROJECT_SOURCE_DIR}/scripts/check_layers.cmake)
add_test(NAME layers.no_header_includes_a_higher_layer
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/include -P ${reid_check_layers})
add_test(NAME layers.check_accepts_a_well_layered_tree
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/good -P ${reid_check_layers})
set(reid_layer_fixtures
    "core_includes_matching=reid/core/base.hpp:5: core \\(layer 0\\) includes \"reid/matching/match.hpp\""
    "detail_includes_io=reid/eval/detail/d.hpp:5: eval \\(layer 1\\) includes \"reid/io/reader.hpp\" of io"
    "adapter_includes_adapter=adapter flann includes \"reid/opencv/adapter.hpp\" of adapter opencv"
    "third_party_outside_adapter=descriptors includes <opencv2/core.hpp>: only reid/opencv/"
    "relative_include=#include \"../io/reader.hpp\": include reid headers as \"reid/...\""
    "unknown_folder=folder reid/newarea/ has no layer")
foreach(entry ${reid_layer_fixtures})
  string(FIND "${entry}" "=" eq)
  string(SUBSTRING "${entry}" 0 ${eq} fixture)
  math(EXPR eq "${eq} + 1")
  string(SUBSTRING "${entry}" ${eq} -1 regex)
  # The checker must fail (exit code) and say why (regex): run through a wrapper that checks both.
  add_test(NAME layers.check_rejects_${fixture}
           COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/${fixture} -DCHECKER=${reid_check_layers}
                   "-DEXPECT=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/expect_violation.cmake)
  set_tests_properties(layers.check_rejects_${fixture} PROPERTIES LABELS layers)
endforeach()
set_tests_properties(layers.no_header_includes_a_higher_layer layers.check_accepts_a_well_layered_tree PROPERTIES LABELS layers)

# ODR: two translation units that include everything link into one program.
if(TARGET reid::opencv AND TARGET reid::flann)
  add_executable(test_odr odr/odr_a.cpp odr/odr_b.cpp)
  target_link_libraries(test_odr PRIVATE reid::opencv reid::flann reid_warnings)
  add_test(NAME odr.two_translation_units_link_and_run COMMAND test_odr)
endif()

# Steady-state allocations, counted through a replaced global operator new (its own program).
reid_test(test_alloc SOURCES test_alloc.cpp test_alloc_stream.cpp test_alloc_scale.cpp LIBS reid::reid)
# The replaced operator delete frees what the replaced operator new took from malloc; at -O1 (the
# sanitizer presets) g++ 12 inlines it into GoogleTest's `delete test` and flags the free as mismatched.
# Every unit that includes tests/support/allocation_counter.hpp.
set_source_files_properties(test_alloc.cpp test_alloc_stream.cpp test_alloc_scale.cpp test_alloc_descriptors.cpp test_flann.cpp test_freak_orb.cpp
                            test_surf_brief.cpp PROPERTIES COMPILE_OPTIONS -Wno-mismatched-new-delete)

# Concurrency (also run under ThreadSanitizer: cmake --preset tsan).
# Robot use (issue 11): open-set answers, streaming, persistent and shared galleries. Core only, its own
# program so it builds without the big test binaries. One source per line: several people add here.
reid_test(test_robot SOURCES
          test_open_set.cpp
          test_stream.cpp
          test_gallery_files.cpp
          test_open_set_eval.cpp
          test_scale_gallery.cpp
          LIBS reid::reid)
reid_test(test_concurrency SOURCES test_concurrency.cpp test_shared_gallery.cpp test_stream_shared.cpp LIBS reid::reid LABELS concurrency)

# reid_eval end to end (outputs and command-line errors).
if(TARGET reid_eval AND CMAKE_VERSION VERSION_LESS 3.19)
  message(STATUS "reid: cli.reid_eval needs CMake 3.19 (string(JSON)); not run with ${CMAKE_VERSION}")
elseif(TARGET reid_eval)
  add_test(NAME cli.reid_eval COMMAND ${CMAKE_COMMAND} -DREID_EVAL=$<TARGET_FILE:reid_eval>
                                      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_reid_eval.cmake)
  set_tests_properties(cli.reid_eval PROPERTIES LABELS cli TIMEOUT 300)
  add_test(NAME cli.reid_eval_pcm COMMAND ${CMAKE_COMMAND} -DREID_EVAL=$<TARGET_FILE:reid_eval> -DCROPS=${REID_DATA_DIR}/caviar4reid
                                          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_pcm -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_reid_eval_pcm.cmake)
  set_tests_properties(cli.reid_eval_pcm PROPERTIES LABELS cli TIMEOUT 300)
  add_test(NAME cli.reid_eval_open_set
           COMMAND ${CMAKE_COMMAND} -DREID_EVAL=$<TARGET_FILE:reid_eval> -DUCALGARY=${REID_DATA_DIR}/ucalgary-gait-kinect2
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_open_set -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_reid_eval_open_set.cmake)
  set_tests_properties(cli.reid_eval_open_set PROPERTIES LABELS cli TIMEOUT 600)
endif()

# reid_stream end to end (streaming decisions on the demo and UTKinect, parameter-file errors).
if(TARGET reid_stream)
  add_test(NAME cli.reid_stream COMMAND ${CMAKE_COMMAND} -DREID_STREAM=$<TARGET_FILE:reid_stream>
                                        -DUTKINECT=${REID_DATA_DIR}/utkinect-joints -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_stream
                                        -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_reid_stream.cmake)
  set_tests_properties(cli.reid_stream PROPERTIES LABELS cli TIMEOUT 300)
endif()

# C++20: the same headers, with the policy traits as concepts.
reid_test(test_cxx20 SOURCES test_cxx20.cpp LIBS reid::reid)
set_target_properties(test_cxx20 PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
