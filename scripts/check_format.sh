#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Enforces the committed .clang-format: clang-format in dry-run mode with -Werror over every C++ file
# of include/ tests/ examples/ benchmarks/ fuzz/ (tracked by git, or all files outside a git checkout).
# Fails listing each file that would change. clang-format comes from the Debian package clang-format.
#   scripts/check_format.sh           check (CI: scripts/reid.sh gates)
#   scripts/check_format.sh --list    only print the files that would change, and how many
# Environment: CLANG_FORMAT (default clang-format).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cf="${CLANG_FORMAT:-clang-format}"
if ! command -v "$cf" >/dev/null; then
  echo "check_format: $cf not found: sudo apt-get install clang-format (or set CLANG_FORMAT)" >&2
  exit 2
fi
dirs=(include tests examples benchmarks fuzz)
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files --cached --others --exclude-standard -- "${dirs[@]}" | grep -E '\.(hpp|cpp|h|cc|cxx|hxx)$')
else
  mapfile -t files < <(find "${dirs[@]}" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' -o -name '*.cc' \) | sort)
fi
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  if ! "$cf" --style=file --dry-run -Werror "$f" >/dev/null 2>&1; then
    bad+=("$f")
  fi
done
echo "check_format: $("$cf" --version | head -1), ${#files[@]} files, ${#bad[@]} would change"
if [ "${1:-}" = "--list" ]; then
  printf '  %s\n' "${bad[@]}"
  exit 0
fi
if [ ${#bad[@]} -gt 0 ]; then
  printf '  %s\n' "${bad[@]}"
  echo "check_format: run  $cf -i --style=file <file>  on them (or see the diff: $cf --style=file <file> | diff <file> -)" >&2
  exit 1
fi
