# SPDX-License-Identifier: BSD-3-Clause
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(FATAL_ERROR "reid: the benchmarks need Google Benchmark, not found. Install it (sudo apt-get install "
                      "libbenchmark-dev), set benchmark_DIR / CMAKE_PREFIX_PATH, or configure with -DREID_BUILD_BENCHMARKS=OFF.")
endif()

# reid_benchmark(name SOURCES a.cpp ... LIBS target ...): one Google Benchmark program.
function(reid_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} reid_warnings benchmark::benchmark_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/ helpers shared with the tests
  target_compile_definitions(${name} PRIVATE REID_DATA_DIR="${REID_DATA_DIR}")
endfunction()

reid_benchmark(bench_pipeline SOURCES bench_pipeline.cpp bench_pcm_body.cpp LIBS reid::reid)
# SharedGallery: query throughput on 1 and 2 threads with and without a thread enrolling, the cost of one change.
reid_benchmark(bench_shared_gallery SOURCES bench_shared_gallery.cpp LIBS reid::reid)
# Gallery files: save (durable) and load time and file size of every core gallery kind.
reid_benchmark(bench_gallery_file SOURCES bench_gallery_file.cpp LIBS reid::reid)
if(TARGET reid::opencv)
  reid_benchmark(bench_extract SOURCES bench_sift.cpp bench_orb.cpp bench_surf_brief.cpp LIBS reid::opencv)
endif()
if(TARGET reid::opencv AND TARGET reid::flann)
  reid_benchmark(bench_matching SOURCES bench_matching.cpp LIBS reid::flann reid::opencv)
endif()
# Galleries at scale (issue 11): brute force, FlannGallery and JointIndexGallery, 1,000 to 1,000,000 signatures.
if(TARGET reid::flann)
  reid_benchmark(bench_scale SOURCES bench_scale.cpp LIBS reid::flann)
endif()
# PCM matching and model update, PCL's IterativeClosestPoint beside ours (PCL modules found here only).
if(TARGET reid::pcl)
  set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
  find_package(PCL 1.13 QUIET COMPONENTS common kdtree search registration)
  unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)
  reid_benchmark(bench_pcm SOURCES bench_pcm.cpp LIBS reid::pcl pcl_kdtree pcl_search pcl_registration)
  # g++ 12 -O2 flags PCL 1.13's own SVD step (transformation_estimation_svd.hpp, inlined SSE loads of a
  # Vector3f) with -Warray-bounds; the warning is in PCL, not in our code.
  target_compile_options(bench_pcm PRIVATE -Wno-array-bounds)
endif()
# The 3D descriptors at 15 joints, PCL's estimators beside ours in one binary (PFH, PFHRGB, FPFH, SHOT,
# SHOTRGB, and the normals they need; pcl_features found here only).
if(TARGET reid::pcl)
  set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
  find_package(PCL 1.13 QUIET COMPONENTS common kdtree search features)
  unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)
  reid_benchmark(bench_3d SOURCES bench_pfh.cpp bench_shot.cpp LIBS reid::pcl pcl_kdtree pcl_search pcl_features)
endif()
