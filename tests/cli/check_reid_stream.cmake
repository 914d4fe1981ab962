# SPDX-License-Identifier: BSD-3-Clause
# cmake -DREID_STREAM=... -DWORK=... [-DUTKINECT=dir] -P check_reid_stream.cmake
# reid_stream end to end on the demo: the pipeline comes from a parameter file through the runtime
# choice; every enrolled person's track (including the one who left and came back under a new
# track id) is named correctly within a few frames and stays so; the stranger is never named; the
# track of the person who left is forgotten. Bad parameter files and names fail clearly.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
function(expect_fail what regex)
  execute_process(COMMAND ${REID_STREAM} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${what}: expected a non-zero exit, got 0\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "${regex}")
    message(FATAL_ERROR "${what}: stderr does not match '${regex}':\n${err}")
  endif()
endfunction()

# The summary line of `track` in `out`: sets truth, final, from, named of the caller.
function(summary out track)
  if(NOT out MATCHES "summary track=${track} truth=([a-z0-9]+) final=([a-z0-9]+) right_from_frame=(-?[0-9]+) ever_named=([a-z]+)")
    message(FATAL_ERROR "no summary for track ${track}:\n${out}")
  endif()
  set(truth ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(final ${CMAKE_MATCH_2} PARENT_SCOPE)
  set(from ${CMAKE_MATCH_3} PARENT_SCOPE)
  set(named ${CMAKE_MATCH_4} PARENT_SCOPE)
endfunction()

file(WRITE ${WORK}/demo.yaml "# reid_stream on the demo\npipeline: sps-sift\nmax_distance: .inf\nmin_margin: 0.06   # measured: every stranger frame below, most frames of known people above\nhistory_frames: 15\ntrack_timeout: 0.5\nmin_votes: 3\nmin_share: 0.5\n")
# With `gallery: FILE`: the first run enrols and saves it, the second loads it (a restart) and must
# decide the same; a corrupt file is an error naming it, and the file is left as it is.
file(READ ${WORK}/demo.yaml demo_yaml)
file(WRITE ${WORK}/persist.yaml "${demo_yaml}gallery: ${WORK}/people.reidgal\n")
set(run 0)
foreach(cfg demo persist persist)
  math(EXPR run "${run} + 1")
  execute_process(COMMAND ${REID_STREAM} --demo --config ${WORK}/${cfg}.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "reid_stream --config ${cfg}.yaml failed (${rc}):\n${out}\n${err}")
  endif()
  if(NOT out MATCHES "pipeline sps-sift")
    message(FATAL_ERROR "the configured pipeline is not the one that ran:\n${out}")
  endif()
  foreach(track 1 2 4 5)  # enrolled people; 4 is person 0 back under a new track id
    summary("${out}" ${track})
    if(NOT final STREQUAL truth OR from LESS 0 OR from GREATER 10)
      message(FATAL_ERROR "track ${track} (person ${truth}): final ${final}, right from frame ${from} (expected right "
                          "from frame 10 at the latest)\n${out}")
    endif()
  endforeach()
  summary("${out}" 3)  # the stranger
  if(NOT truth STREQUAL "stranger" OR NOT final STREQUAL "unknown" OR NOT named STREQUAL "no")
    message(FATAL_ERROR "the stranger's track 3: final ${final}, ever named: ${named}\n${out}")
  endif()
  if(NOT out MATCHES "track 1 forgotten")
    message(FATAL_ERROR "track 1 (person 0 left) was not forgotten:\n${out}")
  endif()
  if(NOT out MATCHES "track 3 frame [0-9]+: unknown")
    message(FATAL_ERROR "no decision line for the stranger:\n${out}")
  endif()
  if(run EQUAL 2 AND NOT out MATCHES "saved gallery ${WORK}/people.reidgal")
    message(FATAL_ERROR "the first run with a gallery file did not save it:\n${out}")
  endif()
  if(run EQUAL 3 AND NOT out MATCHES "loaded gallery ${WORK}/people.reidgal: 5 identities, 5 names")
    message(FATAL_ERROR "the second run did not load the saved gallery:\n${out}")
  endif()
  if(run EQUAL 3 AND out MATCHES "enrolled person")
    message(FATAL_ERROR "the second run enrolled again instead of loading:\n${out}")
  endif()
endforeach()
file(WRITE ${WORK}/people.reidgal "not a gallery\n")  # corrupt (every truncation and bit flip: GalleryFiles.*)
file(SIZE ${WORK}/people.reidgal truncated_size)
expect_fail("a corrupt gallery file" "cannot load the gallery: .*people.reidgal.*left as it is" --demo --config
            ${WORK}/persist.yaml)
file(SIZE ${WORK}/people.reidgal after_size)
if(NOT after_size EQUAL truncated_size)
  message(FATAL_ERROR "the unreadable gallery file was overwritten")
endif()

# The pipeline name is checked where it is read, with its line; an unknown key too.
file(WRITE ${WORK}/bad_name.yaml "# x\npipeline: sps-nothing\n")
expect_fail("unknown pipeline" "bad_name.yaml:2: unknown pipeline 'sps-nothing'; pipelines: sps-sift, .*skeleton"
            --config ${WORK}/bad_name.yaml)
file(WRITE ${WORK}/bad_key.yaml "pipeline: sps-orb\nthreshold: 0.3\n")
expect_fail("unknown key" "bad_key.yaml:2: unknown key 'threshold'; keys: pipeline" --config ${WORK}/bad_key.yaml)
expect_fail("missing file" "/no/such/node.yaml" --config /no/such/node.yaml)
expect_fail("unknown --pipeline" "unknown pipeline 'orb'; pipelines: sps-sift" --pipeline orb)
expect_fail("stray argument" "unknown argument '--fast'" --fast)

# The real skeleton sequence, when the data is there: runs and names most subjects' tracks.
if(UTKINECT AND EXISTS ${UTKINECT}/joints_s01_e01.txt)
  execute_process(COMMAND ${REID_STREAM} --utkinect ${UTKINECT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "summary track=110 truth=stranger")
    message(FATAL_ERROR "reid_stream --utkinect failed (${rc}):\n${out}\n${err}")
  endif()
  expect_fail("sps on skeletons" "needs colour images" --utkinect ${UTKINECT} --pipeline sps-sift)
endif()
