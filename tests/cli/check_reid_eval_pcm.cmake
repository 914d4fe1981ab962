# SPDX-License-Identifier: BSD-3-Clause
# cmake -DREID_EVAL=... -DWORK=... -DCROPS=... -P check_reid_eval_pcm.cmake
# reid_eval --method pcm / pcm+skeleton / skeleton on a small demo: the PCM methods run end to end and
# re-identify the demo's people far above chance; data without depth is refused with the reason.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${REID_EVAL} --dataset synth:easy --identities 4 --frames 6 --method pcm --method pcm+skeleton
                        --method skeleton --json ${WORK}/pcm.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reid_eval --method pcm failed (${rc}):\n${out}\n${err}")
endif()
file(READ ${WORK}/pcm.json json)
string(JSON n LENGTH "${json}")
if(NOT n EQUAL 3)
  message(FATAL_ERROR "expected 3 methods in the JSON, got ${n}\n${out}")
endif()
# 4 identities: chance rank-1 is 25 %. Floors measured with the default seed (pcm 66.7 % rank-1, R1-Multi
# 75 %; pcm+skeleton 100 %, 100 %): pcm at least twice chance per frame and on 3 of 4 sequences (the gallery
# walks towards the camera, the probes pass in profile: models of the front meet side views), Eq. 5 at
# least 90 % and every sequence right.
set(min_rank1 0.5 0.9)
set(min_r1m 0.75 1)
# The table lists the skeleton methods first, then the PCM ones.
set(names pcm pcm+skeleton)
foreach(k 0 1)
  math(EXPR i "${k} + 1")
  list(GET min_rank1 ${k} want_rank1)
  list(GET min_r1m ${k} want_r1m)
  list(GET names ${k} want_name)
  string(JSON m GET "${json}" ${i} method)
  if(NOT m STREQUAL want_name)
    message(FATAL_ERROR "method ${i} is '${m}', expected '${want_name}'\n${out}")
  endif()
  string(JSON rank1 GET "${json}" ${i} rank1)
  string(JSON r1m GET "${json}" ${i} r1_multi)
  string(JSON probes GET "${json}" ${i} probes)
  string(JSON models GET "${json}" ${i} notes models_enrolled)
  if(NOT models EQUAL 4)
    message(FATAL_ERROR "${m}: ${models} models enrolled, expected one per identity (4)\n${out}")
  endif()
  if(probes LESS 20)
    message(FATAL_ERROR "${m}: only ${probes} of 24 probe frames scored\n${out}")
  endif()
  if(rank1 LESS want_rank1 OR r1m LESS want_r1m)
    message(FATAL_ERROR "${m}: rank-1 ${rank1} (expected >= ${want_rank1}), R1-Multi ${r1m} (expected >= ${want_r1m})\n${out}")
  endif()
endforeach()
# Person crops have no depth, masks or skeletons: the PCM methods refuse them and say why.
if(EXISTS "${CROPS}")
  execute_process(COMMAND ${REID_EVAL} --dataset caviar4reid:${CROPS} --method pcm
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "method pcm does not apply to caviar4reid:.*: it needs depth images, person masks, skeletons")
    message(FATAL_ERROR "pcm on crops must be refused with the reason (rc ${rc}):\n${err}")
  endif()
endif()
