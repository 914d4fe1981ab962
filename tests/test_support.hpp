// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace reid::test {

/// Folder of the real recordings: $REID_DATA_DIR, else the CMake cache value.
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("REID_DATA_DIR"); env && *env) return env;
  return REID_DATA_DIR;
}

/// True under CI (CI=true): absent data is then a failure, never a silent skip.
inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) != "" && std::string(ci) != "0" && std::string(ci) != "false";
}

/// A scratch folder for files a test writes.
inline std::filesystem::path tmp_dir() {
  if (const char* env = std::getenv("REID_TEST_TMP"); env && *env) return env;
  return std::filesystem::temp_directory_path();
}

}  // namespace reid::test

/// Skips (locally) or fails (under CI=true) when a data path is absent.
#define REID_REQUIRE_DATA(path)                                                            \
  do {                                                                                     \
    if (!std::filesystem::exists(path)) {                                                  \
      if (::reid::test::in_ci()) FAIL() << "required data is absent under CI: " << (path); \
      GTEST_SKIP() << "data absent: " << (path) << " (set REID_DATA_DIR)";                 \
    }                                                                                      \
  } while (false)
