# SPDX-License-Identifier: BSD-3-Clause
# CMake 3.16 is the minimum this file, the package config and the tests are written for (no
# find_path REQUIRED, no file(CONFIGURE)); CMakePresets.json and scripts/reid.sh need 3.21 (Debian 12: 3.25).
cmake_minimum_required(VERSION 3.16)
project(reid VERSION 0.1.0 DESCRIPTION "Person re-identification with RGB-D sensors (SPS, PCM)" LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(REID_TOP_LEVEL ON)
else()
  set(REID_TOP_LEVEL OFF)
endif()

# Everything beyond the core headers defaults to ON only when reid is the top-level project: a parent
# that uses add_subdirectory(reid) gets reid::reid and opts in to the rest (set(REID_WITH_OPENCV ON)).
option(REID_INSTALL "Install reid's headers and CMake package (find_package(reid))" ${REID_TOP_LEVEL})
option(REID_WITH_OPENCV "Provide the reid::opencv component (SIFT/ORB references, image I/O, plots; needs libopencv-dev)"
       ${REID_TOP_LEVEL})
option(REID_WITH_FLANN "Provide the reid::flann component (FLANN nearest-neighbour index; needs libflann-dev liblz4-dev)"
       ${REID_TOP_LEVEL})
option(REID_WITH_PCL "Provide the reid::pcl component (PCD clouds in, later the reference 3D descriptors; needs libpcl-dev)"
       ${REID_TOP_LEVEL})
option(REID_BUILD_TESTS "Build the tests (needs libgtest-dev libgmock-dev)" ${REID_TOP_LEVEL})
option(REID_BUILD_EXAMPLES "Build the examples (reid_eval needs REID_WITH_OPENCV and REID_WITH_FLANN)" ${REID_TOP_LEVEL})
option(REID_BUILD_BENCHMARKS "Build the Google Benchmark programs (needs libbenchmark-dev)" ${REID_TOP_LEVEL})
option(REID_HEADER_CHECK "Compile every public header on its own in the default build (tests/CMakeLists.txt). The sanitizer and clang gates turn it off: it has no run time, and there clang-tidy compiles each header alone" ON)
option(REID_BUILD_FUZZERS "Build the libFuzzer targets of the file readers (clang only)" OFF)
set(REID_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the real recordings (../shared/data)")

if(REID_TOP_LEVEL)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_program(REID_CCACHE ccache)
  if(REID_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${REID_CCACHE})
  endif()
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(REID_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/reid)

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "reid: Eigen 3.3 or newer not found (its CMake package, Eigen3Config.cmake). "
                      "Install it (sudo apt-get install libeigen3-dev) or set Eigen3_DIR / CMAKE_PREFIX_PATH.")
endif()

# ---- core: header-only, needs only Eigen -----------------------------------------------------
add_library(reid INTERFACE)
add_library(reid::reid ALIAS reid)
target_include_directories(reid INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(reid INTERFACE cxx_std_17)
target_link_libraries(reid INTERFACE Eigen3::Eigen)
set(REID_COMPONENTS)  # the optional components this build provides (and installs)

# ---- OpenCV component ---------------------------------------------------------------------------
set(REID_OPENCV_MODULES core imgproc imgcodecs features2d objdetect)
if(REID_WITH_OPENCV)
  find_package(OpenCV QUIET COMPONENTS ${REID_OPENCV_MODULES})
  if(NOT OpenCV_FOUND)
    message(FATAL_ERROR "reid: the OpenCV component needs OpenCV (modules ${REID_OPENCV_MODULES}), not found. "
                        "Install it (sudo apt-get install libopencv-dev), set OpenCV_DIR / CMAKE_PREFIX_PATH, "
                        "or turn the component off: -DREID_WITH_OPENCV=OFF.")
  endif()
  add_library(reid_opencv INTERFACE)
  add_library(reid::opencv ALIAS reid_opencv)
  set_target_properties(reid_opencv PROPERTIES EXPORT_NAME opencv)
  list(TRANSFORM REID_OPENCV_MODULES PREPEND opencv_ OUTPUT_VARIABLE reid_opencv_targets)
  target_link_libraries(reid_opencv INTERFACE reid ${reid_opencv_targets})
  list(APPEND REID_COMPONENTS opencv)
endif()

# ---- FLANN component (header-only use of FLANN's C++ API, plus lz4) ------------------------------
if(REID_WITH_FLANN)
  include(${PROJECT_SOURCE_DIR}/cmake/reidFindFLANN.cmake)
  reid_find_flann()
  if(NOT REID_FLANN_FOUND)
    message(FATAL_ERROR "${REID_FLANN_NOT_FOUND_MESSAGE}")
  endif()
  add_library(reid_flann INTERFACE)
  add_library(reid::flann ALIAS reid_flann)
  set_target_properties(reid_flann PROPERTIES EXPORT_NAME flann)
  # In the build tree the paths found here; once installed, the imported target that the package
  # config creates with the same search on the user's machine (so the installed tree is relocatable).
  target_include_directories(reid_flann SYSTEM INTERFACE $<BUILD_INTERFACE:${REID_FLANN_INCLUDE_DIR}>
                                                         $<BUILD_INTERFACE:${REID_LZ4_INCLUDE_DIR}>)
  target_link_libraries(reid_flann INTERFACE reid $<BUILD_INTERFACE:${REID_LZ4_LIBRARY}>
                                             $<INSTALL_INTERFACE:reid::flann_dependency>)
  list(APPEND REID_COMPONENTS flann)
endif()
# ---- PCL component (PCD I/O now; the reference 3D descriptors of issue 10 add their PCL modules here) ---
set(REID_PCL_MODULES common io)
if(REID_WITH_PCL)
  # PCL's io module takes VTK as an optional dependency, for VTK file formats reid does not use. Loaded, it
  # costs seconds of configure time and ~100 libraries on every link line, and Debian 12's VTK 9.1 cannot
  # be loaded without MPI found first (VTK::mpi names MPI::MPI_C: every target linking pcl_io fails to
  # generate). So PCL is found with VTK disabled, unless the project found VTK itself.
  set(reid_hide_vtk OFF)
  if(NOT VTK_FOUND AND NOT DEFINED CMAKE_DISABLE_FIND_PACKAGE_VTK)
    set(reid_hide_vtk ON)
    set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
  endif()
  find_package(PCL 1.13 QUIET COMPONENTS ${REID_PCL_MODULES})
  if(reid_hide_vtk)
    unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)
  endif()
  if(NOT PCL_FOUND)
    string(REPLACE ";" " " reid_pcl_modules_text "${REID_PCL_MODULES}")
    message(FATAL_ERROR "reid: the PCL component needs PCL 1.13 or newer (modules ${reid_pcl_modules_text}), not found. "
                        "Install it (sudo apt-get install libpcl-dev), set PCL_DIR / CMAKE_PREFIX_PATH, "
                        "or turn the component off: -DREID_WITH_PCL=OFF.")
  endif()
  add_library(reid_pcl INTERFACE)
  add_library(reid::pcl ALIAS reid_pcl)
  set_target_properties(reid_pcl PROPERTIES EXPORT_NAME pcl)
  list(TRANSFORM REID_PCL_MODULES PREPEND pcl_ OUTPUT_VARIABLE reid_pcl_targets)
  target_link_libraries(reid_pcl INTERFACE reid ${reid_pcl_targets})
  list(APPEND REID_COMPONENTS pcl)
endif()
string(REPLACE ";" ", " reid_comp_text "core;${REID_COMPONENTS}")
message(STATUS "reid ${PROJECT_VERSION}: components ${reid_comp_text}")

# ---- warnings for our own targets only (never on the interface targets) --------------------------
add_library(reid_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(reid_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion -Werror)
endif()

# ---- install + export: one export set per component, loaded by reidConfig.cmake on request --------
if(REID_INSTALL)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS reid EXPORT reidTargets)
  install(EXPORT reidTargets NAMESPACE reid:: DESTINATION ${REID_CMAKE_INSTALL_DIR})
  export(EXPORT reidTargets NAMESPACE reid:: FILE ${PROJECT_BINARY_DIR}/reidTargets.cmake)
  foreach(comp ${REID_COMPONENTS})
    install(TARGETS reid_${comp} EXPORT reid_${comp}Targets)
    install(EXPORT reid_${comp}Targets NAMESPACE reid:: DESTINATION ${REID_CMAKE_INSTALL_DIR})
    export(EXPORT reid_${comp}Targets NAMESPACE reid:: FILE ${PROJECT_BINARY_DIR}/reid_${comp}Targets.cmake)
  endforeach()
  configure_file(cmake/reidFindFLANN.cmake ${PROJECT_BINARY_DIR}/reidFindFLANN.cmake COPYONLY)  # build-tree package
  configure_package_config_file(cmake/reidConfig.cmake.in ${PROJECT_BINARY_DIR}/reidConfig.cmake
                                INSTALL_DESTINATION ${REID_CMAKE_INSTALL_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/reidConfigVersion.cmake COMPATIBILITY SameMinorVersion
                                   ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/reidConfig.cmake ${PROJECT_BINARY_DIR}/reidConfigVersion.cmake
                cmake/reidFindFLANN.cmake DESTINATION ${REID_CMAKE_INSTALL_DIR})
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/reid)
endif()

if(REID_BUILD_TESTS)
  enable_testing()
endif()
if(REID_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(REID_BUILD_TESTS)
  add_subdirectory(tests)  # after examples: the CLI test runs reid_eval
endif()
if(REID_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(REID_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
