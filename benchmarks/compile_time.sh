#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Compile cost of reid's headers for a user: g++ -O2 wall time of one translation unit per row,
# best of N runs (and the CPU time, user + sys, of that run: less sensitive to a loaded machine), printed
# as the Markdown table of benchmarks/README.md ("Compile time").
#   benchmarks/compile_time.sh [RUNS]        (default 3; run it on an idle machine)
# Environment: CXX (default g++), CXXFLAGS (default -std=c++17 -O2), EIGEN (default /usr/include/eigen3),
# OPENCV (default /usr/include/opencv4). ccache is bypassed: the compiler is called directly.
# With TRACE=DIR it also writes clang -ftime-trace JSON files of every row into DIR (clang++ needed).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-3}"
cxx="${CXX:-g++}"
read -r -a flags <<< "${CXXFLAGS:--std=c++17 -O2}"
eigen="${EIGEN:-/usr/include/eigen3}"
opencv="${OPENCV:-/usr/include/opencv4}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
inc=(-I"$here/include" -isystem "$eigen" -isystem "$opencv")

# label|source: "h:<header>[,<header>...]" is a unit that includes only those headers; "c:<code>" a unit of
# that code; "f:<path>" is a file of the repo.
units=(
  "baseline: empty main()|c:int main() { return 0; }"
  "baseline: <Eigen/Core>|h:Eigen/Core"
  "baseline: <Eigen/Core> + <Eigen/Geometry>|h:Eigen/Core,Eigen/Geometry"
  "baseline: <Eigen/Core> + <filesystem>|h:Eigen/Core,filesystem"
  "baseline: <opencv2/core.hpp>|h:opencv2/core.hpp"
  "baseline: <opencv2/features2d.hpp>|h:opencv2/features2d.hpp"
  "baseline: <flann/flann.hpp>|h:flann/flann.hpp"
  "reid/core/signature.hpp|h:reid/core/signature.hpp"
  "reid/core/skeleton.hpp|h:reid/core/skeleton.hpp"
  "reid/core/camera.hpp|h:reid/core/camera.hpp"
  "reid/core/concepts.hpp|h:reid/core/concepts.hpp"
  "reid/matching/gallery.hpp|h:reid/matching/gallery.hpp"
  "reid/aggregators/aggregators.hpp|h:reid/aggregators/aggregators.hpp"
  "reid/descriptors/sift.hpp|h:reid/descriptors/sift.hpp"
  "reid/pipeline/sps_pipeline.hpp|h:reid/pipeline/sps_pipeline.hpp"
  "reid/eval/report.hpp|h:reid/eval/report.hpp"
  "reid/io/gallery_file.hpp|h:reid/io/gallery_file.hpp"
  "reid/io/camera_xml.hpp|h:reid/io/camera_xml.hpp"
  "reid/synth/people.hpp|h:reid/synth/people.hpp"
  "reid/reid.hpp (umbrella)|h:reid/reid.hpp"
  "reid/reid.hpp without io/ (what the umbrella would cost without the file readers)|x:io"
  "reid/reid.hpp + reid/synth/people.hpp (= reid/reid.hpp before the synth cut)|h:reid/reid.hpp,reid/synth/people.hpp"
  "reid/opencv/sift.hpp|h:reid/opencv/sift.hpp"
  "reid/reid_opencv.hpp (umbrella, adapters only)|h:reid/reid_opencv.hpp"
  "reid/reid.hpp + reid/reid_opencv.hpp|h:reid/reid.hpp,reid/reid_opencv.hpp"
  "reid/flann/flann_gallery.hpp|h:reid/flann/flann_gallery.hpp"
  "reid/reid_flann.hpp (umbrella, adapter only)|h:reid/reid_flann.hpp"
  "reid/reid.hpp + reid/reid_flann.hpp|h:reid/reid.hpp,reid/reid_flann.hpp"
  "SPS program, narrow headers (tests/consumer/main.cpp)|f:tests/consumer/main.cpp"
  "SPS program + synth (examples/custom_descriptor.cpp)|f:examples/custom_descriptor.cpp"
)

echo "| translation unit | g++ -O2 wall time (s) | CPU time (s) |"
echo "|---|---|---|"
TIMEFORMAT='%R %U %S'
i=0
for entry in "${units[@]}"; do
  label="${entry%%|*}"
  spec="${entry#*|}"
  src="$work/u$i.cpp"
  case "$spec" in
    h:*)
      : > "$src"
      IFS=, read -r -a hs <<< "${spec#h:}"
      for h in "${hs[@]}"; do printf '#include <%s>\n' "$h" >> "$src"; done
      printf 'int main() { return 0; }\n' >> "$src"
      ;;
    c:*) printf '%s\n' "${spec#c:}" > "$src" ;;
    x:*)  # the umbrella reid.hpp minus the lines that include reid/<area>/
      grep -v -e "#include \"reid/${spec#x:}/" -e "#pragma once" "$here/include/reid/reid.hpp" > "$src"
      printf 'int main() { return 0; }\n' >> "$src"
      ;;
    f:*) src="$here/${spec#f:}" ;;
  esac
  best=""
  cpu=""
  for ((r = 0; r < runs; ++r)); do
    { time "$cxx" "${flags[@]}" "${inc[@]}" -c "$src" -o "$work/u$i.o" 2> "$work/err"; } 2> "$work/time" ||
      { cat "$work/err" >&2; exit 1; }
    read -r real user sys < "$work/time"
    if [ -z "$best" ] || [ "$(echo "$real < $best" | bc -l)" = 1 ]; then
      best=$real
      cpu=$(echo "$user + $sys" | bc -l)
    fi
  done
  if [ -n "${TRACE:-}" ]; then
    mkdir -p "$TRACE"
    clang++ "${flags[@]}" "${inc[@]}" -ftime-trace -c "$src" -o "$TRACE/u$i.o"
    mv "$TRACE/u$i.json" "$TRACE/$(echo "$label" | tr -c 'A-Za-z0-9_.\n' '_').json"
    rm -f "$TRACE/u$i.o"
  fi
  printf '| %s | %.2f | %.2f |\n' "$label" "$best" "$cpu"
  i=$((i + 1))
done
