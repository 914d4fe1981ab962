#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# clang-tidy (configuration: .clang-tidy) on every public header, through the generated tidy units
# of BUILD_DIR (tests/tidy/*.cpp: every header of one dependency group, two dozen per unit, so each
# header and what it includes is analysed once), on REID_TIDY_JOBS units at a time (default 2, the
# cores of the CI machine). REID_TIDY_UNITS=header_check analyses the one-header-per-unit files of
# the header check instead (each header as a user includes it alone: the same findings, 4x slower).
set -euo pipefail
build="${1:?usage: scripts/clang_tidy.sh BUILD_DIR}"
jobs="${REID_TIDY_JOBS:-2}"
cd "$(dirname "${BASH_SOURCE[0]}")/.."
kind="${REID_TIDY_UNITS:-tidy}"
mapfile -t units < <(find "$build/tests/$kind" -name '*.cpp' | sort)
[ ${#units[@]} -gt 0 ] || { echo "clang_tidy: no units in $build/tests/$kind" >&2; exit 1; }
headers=$(find include/reid -name '*.hpp' | wc -l)
logs="$build/clang_tidy_logs"
rm -rf "$logs"
mkdir -p "$logs"
# Each unit writes its own log; a unit that fails leaves a .failed marker beside it.
printf '%s\n' "${units[@]}" | xargs -P "$jobs" -I{} sh -c \
  'log="$1/$(basename "$2").log"; clang-tidy -p "$0" --quiet "$2" > "$log" 2>&1 || touch "$log.failed"' \
  "$build" "$logs" {}
fail=0
for marker in "$logs"/*.failed; do
  [ -e "$marker" ] || continue
  cat "${marker%.failed}"
  fail=1
done
[ $fail -eq 0 ] && echo "clang-tidy: ${headers} headers clean (${#units[@]} units of $build/tests/$kind)"
exit $fail
