# SPDX-License-Identifier: BSD-3-Clause
# The layer check of ../shared/DESIGN.md ("Where dependencies enter"): no header includes a header of
# a higher layer, no adapter includes another adapter, third-party libraries enter only in their
# adapter, and reid headers include each other only as "reid/...". Exits non-zero with one line per
# violation (file:line: what and why).
#   cmake -DROOT=<folder holding reid/> -P scripts/check_layers.cmake
# Run by CTest as layers.* (tests/CMakeLists.txt), on the real tree and on fixtures.
cmake_minimum_required(VERSION 3.16)

# ---- the table: the one place that says which folder sits where -----------------------------------
# Area = first folder below reid/ (detail/ and any deeper folder belong to their area); headers directly
# in reid/ are the umbrellas. A header may include headers of its own rank or lower ranks only.
set(reid_layer_ranks
    core=0
    keypoints=1 descriptors=1 descriptors3d=1 distances=1 joints=1 matching=1 aggregators=1 eval=1 pipeline=1
    pcm=1 registration=1 search=1 stream=1 runtime=1
    opencv=2 flann=2 pcl=2
    io=3 synth=3 datasets=3
    bench=4
    umbrella=4)
# bench/ (the Google Benchmark fixture of any pipeline) sits above everything it measures; no umbrella
# includes it, so only the benchmark programs pull in Google Benchmark.
# Adapters are independent of each other (reid::flann must not need OpenCV).
set(reid_layer_adapters opencv flann pcl)
# Third-party include prefixes that only their adapter (and the umbrellas) may include. Eigen and the
# standard library (and the system's C headers) are open to every layer.
set(reid_layer_third_party opencv2=opencv opencv=opencv flann=flann pcl=pcl vtk=pcl boost=pcl lz4=flann benchmark=bench)
# -----------------------------------------------------------------------------------------------------

if(NOT ROOT OR NOT IS_DIRECTORY "${ROOT}/reid")
  message(FATAL_ERROR "check_layers: -DROOT=<folder holding reid/> is required (got '${ROOT}')")
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE)

foreach(entry ${reid_layer_ranks})
  string(REPLACE "=" ";" kv "${entry}")
  list(GET kv 0 k)
  list(GET kv 1 v)
  set(rank_${k} ${v})
endforeach()
foreach(entry ${reid_layer_third_party})
  string(REPLACE "=" ";" kv "${entry}")
  list(GET kv 0 k)
  list(GET kv 1 v)
  set(third_${k} ${v})
endforeach()

# area_of(<path below ROOT> <out>): "core", "opencv", ..., or "umbrella".
function(area_of rel out)
  string(REGEX MATCH "^reid/([^/]+)/" m "${rel}")
  if(m)
    set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
  else()
    set(${out} umbrella PARENT_SCOPE)
  endif()
endfunction()

set(violations 0)
set(report "")
macro(violation text)
  math(EXPR violations "${violations} + 1")
  string(APPEND report "  ${text}\n")
endmacro()

file(GLOB_RECURSE headers RELATIVE "${ROOT}" "${ROOT}/reid/*.hpp" "${ROOT}/reid/*.h")
list(SORT headers)
set(checked 0)
foreach(rel ${headers})
  math(EXPR checked "${checked} + 1")
  area_of("${rel}" area)
  if(NOT DEFINED rank_${area})
    violation("${rel}: folder reid/${area}/ has no layer: add it to the table in scripts/check_layers.cmake")
    continue()
  endif()
  set(rank ${rank_${area}})
  file(READ "${ROOT}/${rel}" text)
  # One list element per line (';' and brackets would confuse CMake's list splitting).
  string(REPLACE ";" "<sc>" text "${text}")
  string(REPLACE "[" "<lb>" text "${text}")
  string(REPLACE "]" "<rb>" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]+)[>\"]")
      continue()
    endif()
    set(kind "${CMAKE_MATCH_1}")
    set(inc "${CMAKE_MATCH_2}")
    set(where "${rel}:${n}")
    if(kind STREQUAL "\"")
      if(NOT inc MATCHES "^reid/")
        violation("${where}: #include \"${inc}\": include reid headers as \"reid/...\" (relative includes escape this check)")
        continue()
      endif()
      if(NOT EXISTS "${ROOT}/${inc}")
        violation("${where}: #include \"${inc}\": no such header")
        continue()
      endif()
      area_of("${inc}" to)
      if(NOT DEFINED rank_${to})
        violation("${where}: #include \"${inc}\": folder reid/${to}/ has no layer in scripts/check_layers.cmake")
        continue()
      endif()
      if(rank_${to} GREATER rank)
        violation("${where}: ${area} (layer ${rank}) includes \"${inc}\" of ${to} (layer ${rank_${to}}): a lower layer must not include a higher one")
      elseif(NOT to STREQUAL area AND area IN_LIST reid_layer_adapters AND to IN_LIST reid_layer_adapters)
        violation("${where}: adapter ${area} includes \"${inc}\" of adapter ${to}: adapters must not depend on each other")
      endif()
    else()
      string(REGEX MATCH "^[^/.]+" top "${inc}")
      if(DEFINED third_${top} AND NOT area STREQUAL third_${top} AND NOT area STREQUAL "umbrella")
        violation("${where}: ${area} includes <${inc}>: only reid/${third_${top}}/ may include ${top} headers")
      endif()
    endif()
  endforeach()
endforeach()

if(checked EQUAL 0)
  message(FATAL_ERROR "check_layers: no headers under ${ROOT}/reid")
endif()
if(violations GREATER 0)
  message(FATAL_ERROR "check_layers: ${violations} layering violation(s) in ${checked} headers under ${ROOT}:\n${report}")
endif()
message(STATUS "check_layers: ${checked} headers under ${ROOT}, layering holds")
