#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# One entry point for set-up on a fresh Debian 12 machine.
#   scripts/reid.sh demo   install what is missing, build reid_eval, run it on the built-in synthetic people
#   scripts/reid.sh test   install what is missing, build everything, run the whole test suite (CTest)
#   scripts/reid.sh gates  the reliability gates (after test): clang-format check (.clang-format), one clang++
#                          -Werror build with ASan+UBSan and its test run, clang-tidy on every public header,
#                          a bounded libFuzzer run of every reader, the concurrency tests under TSan
#   scripts/reid.sh deps   only install the missing Debian packages
# Environment: BUILD_DIR (default build), JOBS (default: number of cores), REID_DATA_DIR (real recordings,
# default ../shared/data), CMAKE_ARGS (extra configure arguments).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
build="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

# package: why we need it
packages=(
  "g++:the C++17 compiler"
  "cmake:the build system"
  "ninja-build:fast parallel builds"
  "ccache:fast rebuilds of the heavy OpenCV/PCL translation units"
  "pkg-config:locating libraries"
  "libeigen3-dev:core linear algebra (the only dependency of the core headers)"
  "libopencv-dev:OpenCV, the reference SIFT/ORB and image I/O/plots (reid::opencv)"
  "libflann-dev:FLANN nearest-neighbour indices (reid::flann)"
  "liblz4-dev:needed by FLANN's headers"
  "libpcl-dev:PCL, PCD point clouds in and the reference 3D descriptors (reid::pcl)"
  "libgtest-dev:GoogleTest for the tests"
  "libgmock-dev:GoogleMock (GoogleTest's CMake package expects it)"
  "libbenchmark-dev:Google Benchmark for benchmarks/"
  "python3-pil:Pillow, for the Pareto plot (PNG) of benchmarks/configs_table.py"
  "opencv-data:OpenCV's face cascades, for PCM's optional front-facing frame filter"
)

# Extra packages of the reliability gates only.
gate_packages=(
  "clang:clang++ for the -Werror build and libFuzzer"
  "libclang-rt-14-dev:libFuzzer and the sanitizer runtimes of clang"
  "clang-tidy:static analysis of the headers"
  "clang-format:the formatting check of the committed .clang-format (scripts/check_format.sh)"
)

install_deps() {
  local missing=() why=()
  for entry in "$@"; do
    local pkg="${entry%%:*}"
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
      why+=("  $pkg - ${entry#*:}")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "reid: all Debian packages are present"
    return
  fi
  echo "reid: installing missing Debian packages:"
  printf '%s\n' "${why[@]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

configure() {
  local gen=()
  command -v ninja >/dev/null && gen=(-G Ninja)
  # shellcheck disable=SC2086
  cmake -S . -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
}

case "${1:-}" in
  deps)
    install_deps "${packages[@]}"
    ;;
  demo)
    install_deps "${packages[@]}"
    configure
    cmake --build "$build" -j "$jobs" --target reid_eval
    "$build/examples/reid_eval" --demo --json "$build/demo.json" --plot "$build/demo_cmc.png"
    echo "reid: results in $build/demo.json, CMC plot in $build/demo_cmc.png"
    ;;
  test)
    install_deps "${packages[@]}"
    configure
    cmake --build "$build" -j "$jobs"
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
    ;;
  gates)
    install_deps "${packages[@]}" "${gate_packages[@]}"
    t0=$SECONDS
    echo "== gate: formatting (.clang-format, check mode)"
    bash scripts/check_format.sh
    # One clang++ build serves three gates: -Werror (reid_warnings) on the tests and fuzzers (examples/ and
    # benchmarks/ are g++'s, in the test stage), AddressSanitizer + UndefinedBehaviorSanitizer on every
    # test, and the compile commands clang-tidy and the fuzzers use.
    echo "== gate: clang++ -Werror build with AddressSanitizer + UndefinedBehaviorSanitizer"
    cmake --preset asan
    cmake --build --preset asan -j "$jobs"
    echo "== gate: the tests under ASan + UBSan, $((SECONDS - t0)) s so far"
    ctest --preset asan -j "$jobs"
    echo "== gate: clang-tidy, $((SECONDS - t0)) s so far"
    bash scripts/clang_tidy.sh build-asan
    echo "== gate: fuzzers, $((SECONDS - t0)) s so far"
    bash fuzz/run_fuzzers.sh build-asan "${REID_FUZZ_SECONDS:-7}"
    echo "== gate: ThreadSanitizer (concurrency tests), $((SECONDS - t0)) s so far"
    cmake --preset tsan
    cmake --build build-tsan -j "$jobs" --target test_concurrency test_flann
    ctest --preset tsan -j "$jobs"
    build-tsan/tests/test_flann --gtest_filter='*Concurrent*'  # FLANN's lazily built index under TSan too
    echo "== gates passed in $((SECONDS - t0)) s"
    ;;
  *)
    echo "usage: scripts/reid.sh (demo | test | gates | deps)" >&2
    exit 2
    ;;
esac
