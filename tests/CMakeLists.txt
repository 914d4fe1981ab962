# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest REQUIRED)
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
reid_test(test_core SOURCES test_core.cpp test_matching.cpp test_eval.cpp test_synth.cpp test_io.cpp test_demo.cpp test_tracker.cpp LIBS reid::reid)
# OpenCV and FLANN adapters, checked against the references.
reid_test(test_opencv SOURCES test_sift.cpp test_orb.cpp test_plot.cpp test_alloc_descriptors.cpp LIBS reid::opencv)
reid_test(test_flann SOURCES test_flann.cpp LIBS reid::flann reid::opencv)

# Downstream use: find_package after install, and add_subdirectory.
foreach(mode find_package subdirectory)
  add_test(NAME consumer_${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DREID_SOURCE=${PROJECT_SOURCE_DIR} -DREID_BUILD=${PROJECT_BINARY_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(consumer_${mode} PROPERTIES TIMEOUT 600 LABELS consumer)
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
# the core headers compile with Eigen alone (the layering of DESIGN.md: only reid/opencv/* may
# include OpenCV, only reid/flann/* FLANN).
file(GLOB_RECURSE reid_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/reid/*.hpp)
set(reid_hc_core)
set(reid_hc_opencv)
set(reid_hc_flann)
foreach(h ${reid_headers})
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${h}\"\n#include \"${h}\"\n")
  if(h MATCHES "^reid/opencv/|^reid/reid_opencv")
    list(APPEND reid_hc_opencv ${src})
  elseif(h MATCHES "^reid/flann/|^reid/reid_flann")
    list(APPEND reid_hc_flann ${src})
  else()
    list(APPEND reid_hc_core ${src})
  endif()
endforeach()
add_library(reid_header_check_core OBJECT ${reid_hc_core})
target_link_libraries(reid_header_check_core PRIVATE reid::reid reid_warnings)
if(reid_hc_opencv)
  add_library(reid_header_check_opencv OBJECT ${reid_hc_opencv})
  target_link_libraries(reid_header_check_opencv PRIVATE reid::opencv reid_warnings)
endif()
if(reid_hc_flann)
  add_library(reid_header_check_flann OBJECT ${reid_hc_flann})
  target_link_libraries(reid_header_check_flann PRIVATE reid::flann reid::opencv reid_warnings)
endif()

# ODR: two translation units that include everything link into one program.
add_executable(test_odr odr/odr_a.cpp odr/odr_b.cpp)
target_link_libraries(test_odr PRIVATE reid::opencv reid::flann reid_warnings)
add_test(NAME odr.two_translation_units_link_and_run COMMAND test_odr)

# Steady-state allocations, counted through a replaced global operator new (its own program).
reid_test(test_alloc SOURCES test_alloc.cpp LIBS reid::reid)

# Concurrency (also run under ThreadSanitizer: cmake --preset tsan).
reid_test(test_concurrency SOURCES test_concurrency.cpp LIBS reid::reid LABELS concurrency)

# reid_eval end to end (outputs and command-line errors).
if(TARGET reid_eval)
  add_test(NAME cli.reid_eval COMMAND ${CMAKE_COMMAND} -DREID_EVAL=$<TARGET_FILE:reid_eval>
                                      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_reid_eval.cmake)
  set_tests_properties(cli.reid_eval PROPERTIES LABELS cli TIMEOUT 300)
endif()

# C++20: the same headers, with the policy traits as concepts.
reid_test(test_cxx20 SOURCES test_cxx20.cpp LIBS reid::reid)
set_target_properties(test_cxx20 PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
