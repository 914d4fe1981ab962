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

