#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Runs every libFuzzer target of reid::io for SECONDS_EACH seconds, from seed corpora made in a
# temporary folder out of small slices of the real data (first lines of a few files, a few camera
# files, file names) and of galleries written by fuzz_make_gallery_seed. Exits non-zero when any
# target crashes, leaks, times out or runs out of memory; the reproducer is kept in
# BUILD_DIR/fuzz-artifacts/<target>/ and reported.
#
# usage: fuzz/run_fuzzers.sh BUILD_DIR SECONDS_EACH [TARGET...]
#   BUILD_DIR     a build tree configured with clang and -DREID_BUILD_FUZZERS=ON
#   SECONDS_EACH  -max_total_time of each target
#   TARGET        names without the fuzz_ prefix (default: all)
# environment: REID_DATA_DIR (default: <repo>/../shared/data), FUZZ_JOBS (parallel targets, default 1),
#              FUZZ_KEEP=1 keeps the temporary corpus folder.
set -euo pipefail

if [[ $# -lt 2 ]]; then
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
build=$(cd "$1" && pwd)
seconds=$2
shift 2
all=(utkinect utkinect_labels ucalgary ucalgary_name crop_names crop_manifest camera_xml gallery_file biwi iaslab
     pcd_header)
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=("${all[@]}")

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
data=${REID_DATA_DIR:-$here/../../shared/data}
jobs=${FUZZ_JOBS:-1}

# Build what is missing (a no-op when up to date).
cmake --build "$build" --target fuzz_make_gallery_seed $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null

find_bin() {
  local b
  for b in "$build/fuzz/$1" "$build/$1"; do
    [[ -x $b ]] && { echo "$b"; return 0; }
  done
  echo "run_fuzzers: $1 not found under $build (configured with clang and REID_BUILD_FUZZERS=ON?)" >&2
  return 1
}

work=$(mktemp -d "${TMPDIR:-/tmp}/reid-fuzz.XXXXXX")
if [[ ${FUZZ_KEEP:-0} != 1 ]]; then trap 'rm -rf "$work"' EXIT; fi
artifacts=$build/fuzz-artifacts

# ---- seed corpora ---------------------------------------------------------------------------------
seed() { mkdir -p "$work/seed/$1"; }
put() {  # put TARGET NAME < content
  cat >"$work/seed/$1/$2"
}
for t in "${all[@]}"; do seed "$t"; done
if [[ ! -d $data ]]; then
  echo "run_fuzzers: no data at $data; the text targets start from tiny built-in seeds only" >&2
fi

utk=$data/utkinect-joints
for f in joints_s01_e01 joints_s05_e02 joints_s10_e02; do
  [[ -f $utk/$f.txt ]] || continue
  head -n 2 "$utk/$f.txt" | put utkinect "$f.head"
  echo "$f.txt" | tr -d '\n' | put utkinect "$f.name"
done
[[ -f $utk/joints_s01_e01.txt ]] && head -c 300 "$utk/joints_s01_e01.txt" | put utkinect truncated
if [[ -f $utk/actionLabel.txt ]]; then
  head -n 12 "$utk/actionLabel.txt" | put utkinect_labels first_block
  tail -n 12 "$utk/actionLabel.txt" | put utkinect_labels last_block_with_nan
  sed -n '12,23p' "$utk/actionLabel_modified.txt" | put utkinect_labels modified_block
fi
printf 's01_e01\nwalk: 1 2\ncarry:  NaN NaN\n' | put utkinect_labels tiny

ucal=$data/ucalgary-gait-kinect2
for f in sub1/Run1/subject1_Seq_1_Gen_F_GeometricPositions_N.csv sub14/Run3/subject14_Seq_3_Gen_F_GeometricPositions_AR.csv \
         sub2/Run7/subject2_Seq_7_Gen_M_GeometricPositions_OA.csv; do
  [[ -f $ucal/$f ]] || continue
  head -n 3 "$ucal/$f" | put ucalgary "$(basename "$f").head"
done
: | put ucalgary empty
if [[ -d $ucal ]]; then
  i=0
  while IFS= read -r f; do
    printf '%s' "$(basename "$f")" | put ucalgary_name "name$i"
    i=$((i + 1))
  done < <(find "$ucal" -name '*.csv' | sort | awk 'NR % 25 == 1')
fi
printf 'subject21_Seq_4_Gen_M_GeometricPositions_AR.csv' | put ucalgary_name known_empty

i=0
for d in caviar4reid viper; do
  [[ -d $data/$d/images ]] || continue
  while IFS= read -r f; do
    printf '%s' "$f" | put crop_names "name$i"
    i=$((i + 1))
  done < <(ls "$data/$d/images" | awk 'NR % 150 == 1')
  head -n 4 "$data/$d/manifest.csv" | put crop_manifest "$d.head"
done
printf '0001_011.jpg' | put crop_names caviar
printf '873_180_2.bmp' | put crop_names viper

cam=$data/uva-cv2-person-turn
for n in 0000000000 0000000050 0000000099; do
  [[ -f $cam/${n}_camera.xml ]] && put camera_xml "$n" <"$cam/${n}_camera.xml"
done
printf '<opencv_storage><a type_id="opencv-matrix"><rows>1</rows><cols>1</cols><dt>f</dt><data>1</data></a></opencv_storage>' |
  put camera_xml tiny

# PCD: the headers (and first rows / compressed sizes) of the real clouds.
for f in "$data/uva-cv2-person-turn/0000000000.pcd" "$data/pcl-five-people/five_people.pcd"; do
  [[ -f $f ]] && head -c 600 "$f" | put pcd_header "$(basename "$f").head"
done
printf 'VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3 4\nnan nan nan 0\n' |
  put pcd_header tiny_ascii

"$(find_bin fuzz_make_gallery_seed)" "$work/seed/gallery_file"

# BIWI / IAS-Lab RGBD-ID: no data here; seeds in the documented layout (reid/io/biwi.hpp).
rgbd_skeleton() {  # rgbd_skeleton SEP: 20 joint rows
  local j
  for j in $(seq 0 19); do
    printf '1%s0.%02d%s-0.4%s2.5%s%d%s%d%s%d%s0%s%d%s%d%s0.1%s0.2%s0.3%s0.9\n' "$1" "$j" "$1" "$1" "$1" $((300 + j)) "$1" \
      $((200 + j)) "$1" $((j % 3)) "$1" "$1" $((j > 0 ? j - 1 : 0)) "$1" "$j" "$1" "$1" "$1" "$1"
  done
}
for t in biwi iaslab; do
  rgbd_skeleton ', ' | put "$t" skeleton_commas
  rgbd_skeleton ' ' | put "$t" skeleton_blanks
  rgbd_skeleton ',' | sed -n '1,5p' | put "$t" skeleton_short  # sed reads it all: no SIGPIPE under pipefail
done
printf '0 1 0 1.25\n' | put biwi ground_sdk
printf '0.02,-0.97,0.24,1.1\r\n' | put biwi ground_ydown
printf '00012-skeleton.txt' | put biwi name_skeleton
printf 'TestingB' | put iaslab set_name

# ---- dictionaries: the tokens the parsers compare against ------------------------------------------
mkdir -p "$work/dict"
dict() {  # dict TARGET token...
  local t=$1 w
  shift
  for w in "$@"; do printf '"%s"\n' "$w"; done >"$work/dict/$t.dict"
}
dict camera_xml '<?xml version=\"1.0\"?>' '<opencv_storage>' '</opencv_storage>' ' type_id=\"opencv-matrix\"' '<rows>' \
  '</rows>' '<cols>' '</cols>' '<dt>' '</dt>' '<data>' '</data>' '<intrinsic' '</intrinsic>' '<R' '</R>' '<t' '</t>' \
  '<![CDATA[' ']]>' '<!--' '-->' '<?' '?>' '&amp;' '&lt;' '&#x41;' '&#65;' '/>' '<!DOCTYPE' 'nan' 'e+000'
dict gallery_file 'REIDGAL1' '\x04\x00sift' '\x03\x00orb' '\x09\x00euclidean' '\x07\x00hamming' '\x09\x00kinect_v1' \
  '\x04\x00nite' '\x14\x00\x00\x00' '\x0f\x00\x00\x00' '\x00\x00\xc0\x7f' 'CONF' 'SETG' 'ENTR' 'BOOK' \
  '\x02\x00\x00\x00' '\x03\x00pcm' '\x0c\x00skeleton_d13'
dict utkinect_labels 'NaN' 's01_e01' 'walk:' ': ' 'carry:  NaN NaN'
dict ucalgary_name 'subject' '_Seq_' '_Gen_M' '_Gen_F' '_GeometricPositions_' 'N.csv' 'AR.csv' 'AL.csv' 'OA.csv'
dict crop_names '.jpg' '.bmp' '.JPG' '_1.bmp' '_2.bmp' 'images/'
dict crop_manifest 'file,person_id,image_index,view_assumed,n_views_of_person,width,height' \
  'file,person_id,cam,original_folder,viewpoint_angle_deg,width,height' 'cam_a' 'cam_b' '\x0d\x0a' 'images/'
dict utkinect 'nan' 'inf' 'e-0' 'joints_s' '_e0' '.txt'
dict ucalgary 'nan' 'inf' ',,' 'Foot Left X'
dict biwi 'nan' 'inf' ', ' '-a.jpg' '-b.pgm' '-c.pgm' '-skeleton.txt' '-ground.txt' 'Walking' 'Still'
dict iaslab 'nan' 'inf' ', ' 'TestingA' 'TestingB' 'Training'
dict pcd_header 'VERSION ' 'FIELDS ' 'COLUMNS ' 'SIZE ' 'TYPE ' 'COUNT ' 'WIDTH ' 'HEIGHT ' 'VIEWPOINT ' 'POINTS ' \
  'DATA ascii' 'DATA binary' 'DATA binary_compressed' ' rgba' ' F' ' U' ' 8' '\x0a' '# .PCD v0.7' 'nan' 'e+38'

# ---- run -------------------------------------------------------------------------------------------
run_one() {
  local t=$1 bin log
  bin=$(find_bin "fuzz_$t") || return 1
  mkdir -p "$work/corpus/$t" "$artifacts/$t"
  log=$work/$t.log
  local start=$SECONDS rc=0
  local extra=()
  [[ -f $work/dict/$t.dict ]] && extra+=(-dict="$work/dict/$t.dict")
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$t/" "${extra[@]}" "$work/corpus/$t" "$work/seed/$t" >"$log" 2>&1 || rc=$?
  local runs cov
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo '?')
  if [[ $rc -ne 0 ]]; then
    echo "FAIL fuzz_$t (exit $rc after $((SECONDS - start)) s); artifacts in $artifacts/$t/; log tail:"
    grep -E 'ERROR|SUMMARY|runtime error|uncaught|Test unit written|==[0-9]+==' "$log" | head -20 | sed 's/^/    /'
    cp "$log" "$artifacts/$t/last.log"
    return 1
  fi
  echo "ok   fuzz_$t: $runs runs in $((SECONDS - start)) s, coverage $cov edges, corpus $(ls "$work/corpus/$t" | wc -l) inputs"
}

if [[ $jobs -le 1 ]]; then
  for t in "${targets[@]}"; do
    if run_one "$t"; then echo 0 >"$work/$t.status"; else echo 1 >"$work/$t.status"; fi
  done
else
  for t in "${targets[@]}"; do
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do sleep 1; done
    ( if run_one "$t"; then echo 0 >"$work/$t.status"; else echo 1 >"$work/$t.status"; fi ) &
  done
  wait
fi
failed=0
for t in "${targets[@]}"; do
  [[ $(cat "$work/$t.status" 2>/dev/null || echo 1) == 0 ]] || failed=1
done
if [[ $failed -eq 0 ]]; then echo "all fuzzers clean"; else echo "some fuzzers found bugs"; fi
exit $failed
