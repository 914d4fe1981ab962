# SPDX-License-Identifier: BSD-3-Clause
if(TARGET reid::opencv AND TARGET reid::flann)
  add_executable(reid_eval reid_eval.cpp eval/sps_sift.cpp eval/sps_binary.cpp eval/sps_surf_colour.cpp
                         eval/sps_cloud.cpp eval/keypoint_methods.cpp)
  target_link_libraries(reid_eval PRIVATE reid::opencv reid::flann reid_warnings)
  target_include_directories(reid_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET reid::pcl)  # the pcd dataset kind
    target_link_libraries(reid_eval PRIVATE reid::pcl)
    target_compile_definitions(reid_eval PRIVATE REID_EVAL_WITH_PCL)
  endif()
else()
  message(STATUS "reid: reid_eval not built (it needs REID_WITH_OPENCV=ON and REID_WITH_FLANN=ON)")
endif()

add_executable(custom_descriptor custom_descriptor.cpp)
target_link_libraries(custom_descriptor PRIVATE reid::reid reid_warnings)

# Streaming re-identification replayed on the demo and on UTKinect skeletons (core only).
add_executable(reid_stream reid_stream.cpp)
target_link_libraries(reid_stream PRIVATE reid::reid reid_warnings)


# The benchmark matrix (reid/bench/): only with Google Benchmark, FLANN (its galleries) and OpenCV (the
# dataset kinds of reid_eval it reads). One translation unit per descriptor family (bench/*.cpp), so
# each compiles in well under a minute and -j2 builds two at once.
find_package(benchmark QUIET)
if(benchmark_FOUND AND TARGET reid::opencv AND TARGET reid::flann)
  add_executable(bench_configs bench_configs.cpp bench/bench_configs_sift.cpp bench/bench_configs_surf.cpp
                               bench/bench_configs_binary.cpp bench/bench_configs_freak.cpp
                               bench/bench_configs_custom.cpp bench/bench_configs_3d.cpp)
  target_link_libraries(bench_configs PRIVATE reid::opencv reid::flann reid_warnings benchmark::benchmark)
  target_include_directories(bench_configs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  # The unit that replaces operator new (support/allocation_counter.hpp), as in tests/CMakeLists.txt.
  set_source_files_properties(bench_configs.cpp PROPERTIES COMPILE_OPTIONS -Wno-mismatched-new-delete)
  if(TARGET reid::pcl)  # the pcd dataset kind, as reid_eval
    target_link_libraries(bench_configs PRIVATE reid::pcl)
    target_compile_definitions(bench_configs PRIVATE REID_EVAL_WITH_PCL)
  endif()
elseif(NOT benchmark_FOUND)
  message(STATUS "reid: bench_configs not built (it needs Google Benchmark: libbenchmark-dev)")
else()
  message(STATUS "reid: bench_configs not built (it needs REID_WITH_OPENCV=ON and REID_WITH_FLANN=ON)")
endif()
