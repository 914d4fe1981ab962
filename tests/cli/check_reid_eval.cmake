# SPDX-License-Identifier: BSD-3-Clause
# cmake -DREID_EVAL=... -DWORK=... -P check_reid_eval.cmake
# reid_eval end to end: a small run writes JSON, CSV and PNG with the promised keys; bad
# arguments and unwritable outputs give a clear message and a non-zero exit.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
function(expect_fail what regex)
  execute_process(COMMAND ${REID_EVAL} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${what}: expected a non-zero exit, got 0\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "${regex}")
    message(FATAL_ERROR "${what}: stderr does not match '${regex}':\n${err}")
  endif()
endfunction()

execute_process(COMMAND ${REID_EVAL} --dataset synth:easy --identities 4 --frames 4 --method sps-sift --method sps-orb-nhf
                        --json ${WORK}/r.json --csv ${WORK}/r.csv --plot ${WORK}/r.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reid_eval failed (${rc}):\n${out}\n${err}")
endif()
foreach(col "Extraction ms" "Matching ms" "Rank-1" "nAUC" "R1-Multi" "sps-sift" "sps-orb-nhf")
  if(NOT out MATCHES "${col}")
    message(FATAL_ERROR "the table lacks '${col}':\n${out}")
  endif()
endforeach()
file(READ ${WORK}/r.json json)
string(JSON n LENGTH "${json}")
if(NOT n EQUAL 2)
  message(FATAL_ERROR "expected 2 methods in the JSON, got ${n}")
endif()
foreach(key method dataset rank1 nauc r1_multi cmc probes extraction_ms_per_frame matching_ms_per_frame)
  string(JSON v ERROR_VARIABLE e GET "${json}" 0 ${key})
  if(e)
    message(FATAL_ERROR "JSON lacks key '${key}': ${e}")
  endif()
endforeach()
string(JSON cmc_len LENGTH "${json}" 0 cmc)
if(NOT cmc_len EQUAL 4)
  message(FATAL_ERROR "the CMC of 4 identities has ${cmc_len} points")
endif()
string(JSON m GET "${json}" 1 method)
if(NOT m STREQUAL "sps-orb-nhf")
  message(FATAL_ERROR "second method is '${m}'")
endif()
file(STRINGS ${WORK}/r.csv csv)
list(LENGTH csv rows)
if(NOT rows EQUAL 3)
  message(FATAL_ERROR "CSV has ${rows} lines, expected a header and 2 rows")
endif()
file(READ ${WORK}/r.png png LIMIT 8 HEX)
if(NOT png STREQUAL "89504e470d0a1a0a")
  message(FATAL_ERROR "r.png is not a PNG (${png})")
endif()

expect_fail("no mode" "give exactly one of --demo or --dataset")
expect_fail("unknown method" "unknown method 'sps-nothing'" --demo --method sps-nothing)
expect_fail("unknown kind" "unknown dataset kind 'caviar' in 'caviar:/nowhere'; kinds: synth, caviar4reid, viper" --dataset caviar:/nowhere)
expect_fail("bad number" "--shots needs a whole number" --demo --shots many)
expect_fail("missing value" "--seed needs a value" --demo --seed)
expect_fail("unwritable json" "cannot open" --dataset synth:easy --identities 2 --frames 1 --method sps-orb
            --json ${WORK}/no/such/dir/r.json)
# As a new user tries it.
expect_fail("bare path" "expected KIND:PATH for --dataset, got '/nowhere'; kinds: synth, caviar4reid" --dataset /nowhere)
expect_fail("stray argument" "a dataset is given as --dataset KIND:PATH" /nowhere)
expect_fail("missing folder, one prefix" "^reid_eval: /nowhere/caviar: no such folder" --dataset caviar4reid:/nowhere/caviar)
expect_fail("plot extension" "--plot: .*unsupported plot file extension '.gif'" --demo --plot ${WORK}/r.gif)
expect_fail("identical trials" "would repeat identical runs" --dataset synth:easy --identities 2 --frames 2 --trials 3)
expect_fail("flag without value" "--demo takes no value" --demo=yes)
# Unwritable outputs are refused before the run: nothing is printed on stdout.
execute_process(COMMAND ${REID_EVAL} --dataset synth:easy --identities 2 --frames 1 --method sps-orb
                        --csv ${WORK}/no/such/dir/r.csv RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--csv .*: cannot open for writing: No such file or directory" OR NOT out STREQUAL "")
  message(FATAL_ERROR "an unwritable --csv must be refused before the run (rc ${rc}):\n${out}\n${err}")
endif()
# --option=VALUE, --shots beyond the frames (recorded, not hidden), JPEG plots, numbers as numbers.
execute_process(COMMAND ${REID_EVAL} --dataset=synth:easy --identities=3 --frames=2 --method=sps-orb --shots=50
                        --json=${WORK}/s.json --plot=${WORK}/s.jpg
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "--option=VALUE run failed (${rc}):\n${out}\n${err}")
endif()
file(READ ${WORK}/s.json json)
string(JSON requested GET "${json}" 0 notes gallery_shots_requested)
string(JSON got GET "${json}" 0 notes gallery_frames_per_identity_max)
string(JSON type TYPE "${json}" 0 notes frames_extracted)
if(NOT requested EQUAL 50 OR NOT got EQUAL 2 OR NOT type STREQUAL "NUMBER")
  message(FATAL_ERROR "--shots 50 on 2 frames: requested ${requested}, drawn ${got}, frames_extracted is ${type}")
endif()
file(READ ${WORK}/s.jpg jpg LIMIT 3 HEX)
if(NOT jpg STREQUAL "ffd8ff")
  message(FATAL_ERROR "s.jpg is not a JPEG (${jpg})")
endif()

# The methods on the person's cloud (3D descriptors, colour histograms) run on the demo's RGB-D frames
# and re-identify: PFHRGB and the global histogram far above chance (25 %) on four easy people.
execute_process(COMMAND ${REID_EVAL} --dataset synth:easy --identities 4 --frames 3 --method sps-pfhrgb-nhf
                        --method sps-shotrgb-nhf --method hist-global --json ${WORK}/cloud.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reid_eval with the cloud methods failed (${rc}):\n${out}\n${err}")
endif()
file(READ ${WORK}/cloud.json json)
foreach(i 0 2)
  string(JSON m GET "${json}" ${i} method)
  string(JSON r1 GET "${json}" ${i} rank1)
  if(r1 LESS 0.6)
    message(FATAL_ERROR "${m}: rank-1 ${r1} on four easy demo people, expected >= 0.6\n${out}")
  endif()
endforeach()

# The SIFT-keypoint baseline of SPS Table I (OpenCV's detector in the person mask, ratio test, most
# good matches wins) re-identifies the easy demo people far above chance (25 %), reports its timing
# and keypoints, and refuses --matcher flann (it matches by brute force only).
execute_process(COMMAND ${REID_EVAL} --dataset synth:easy --identities 4 --frames 3 --method sift-keypoints
                        --json ${WORK}/kp.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reid_eval --method sift-keypoints failed (${rc}):\n${out}\n${err}")
endif()
file(READ ${WORK}/kp.json json)
string(JSON r1 GET "${json}" 0 rank1)
string(JSON ex GET "${json}" 0 extraction_ms_per_frame)
string(JSON kp GET "${json}" 0 notes keypoints_per_frame)
if(r1 LESS 0.6 OR NOT ex GREATER 0 OR kp LESS 20)
  message(FATAL_ERROR "sift-keypoints: rank-1 ${r1} (expected >= 0.6 on four easy demo people), extraction "
                      "${ex} ms, ${kp} keypoints a frame (expected >= 20)\n${out}")
endif()
expect_fail("keypoints with flann" "matches by brute force only" --dataset synth:easy --identities 2 --frames 1
            --method sift-keypoints --matcher flann)

execute_process(COMMAND ${REID_EVAL} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "sps-sift-aj-nhf" OR NOT out MATCHES "synth:easy" OR NOT out MATCHES "caviar4reid"
   OR NOT out MATCHES "ucalgary")
  message(FATAL_ERROR "--help does not list the methods and dataset kinds:\n${out}")
endif()
