# SPDX-License-Identifier: BSD-3-Clause
# Locates FLANN's C++ headers and lz4 (which FLANN's headers include and need at link time), for
# reid's own build and for the installed package config alike (CMake 3.16: no find_path REQUIRED).
#
#   reid_find_flann()  sets REID_FLANN_FOUND and, when not found, REID_FLANN_NOT_FOUND_MESSAGE (what
#                      is missing and how to fix it); when found, creates the imported target
#                      reid::flann_dependency (FLANN's include directory + lz4) unless it exists.
# Hints: FLANN_ROOT / LZ4_ROOT (CMake or environment variables), CMAKE_PREFIX_PATH.
include_guard(GLOBAL)

function(reid_find_flann)
  find_path(REID_FLANN_INCLUDE_DIR flann/flann.hpp HINTS ${FLANN_ROOT} ENV FLANN_ROOT PATH_SUFFIXES include
            DOC "Folder that holds flann/flann.hpp (Debian: libflann-dev)")
  find_path(REID_LZ4_INCLUDE_DIR lz4.h HINTS ${LZ4_ROOT} ENV LZ4_ROOT PATH_SUFFIXES include
            DOC "Folder that holds lz4.h (Debian: liblz4-dev)")
  find_library(REID_LZ4_LIBRARY NAMES lz4 liblz4 HINTS ${LZ4_ROOT} ENV LZ4_ROOT PATH_SUFFIXES lib
               DOC "The lz4 library FLANN's headers need (Debian: liblz4-dev)")
  set(missing)
  if(NOT REID_FLANN_INCLUDE_DIR)
    list(APPEND missing "FLANN's headers (flann/flann.hpp, Debian package libflann-dev)")
  endif()
  if(NOT REID_LZ4_INCLUDE_DIR OR NOT REID_LZ4_LIBRARY)
    list(APPEND missing "lz4, needed by FLANN's headers (lz4.h and liblz4, Debian package liblz4-dev)")
  endif()
  if(missing)
    string(REPLACE ";" " and " missing "${missing}")
    set(REID_FLANN_FOUND FALSE PARENT_SCOPE)
    set(REID_FLANN_NOT_FOUND_MESSAGE
        "reid: the FLANN component needs ${missing}, not found. Install them (sudo apt-get install libflann-dev liblz4-dev), point FLANN_ROOT / LZ4_ROOT or CMAKE_PREFIX_PATH at their prefix, or turn the component off: -DREID_WITH_FLANN=OFF (when building reid) / drop the flann component (when using it)."
        PARENT_SCOPE)
    return()
  endif()
  if(NOT TARGET reid::flann_dependency)
    add_library(reid::flann_dependency INTERFACE IMPORTED)
    set_target_properties(reid::flann_dependency PROPERTIES
                          INTERFACE_INCLUDE_DIRECTORIES "${REID_FLANN_INCLUDE_DIR};${REID_LZ4_INCLUDE_DIR}"
                          INTERFACE_LINK_LIBRARIES "${REID_LZ4_LIBRARY}")
  endif()
  set(REID_FLANN_FOUND TRUE PARENT_SCOPE)
  set(REID_FLANN_NOT_FOUND_MESSAGE "" PARENT_SCOPE)
endfunction()
