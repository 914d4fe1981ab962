// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// reid_eval's methods of detected keypoints (SPS Table I's SIFT-keypoint baseline, Sec. III-A): OpenCV's
// SIFT detector on the person region, descriptors matched with Lowe's ratio test, the identity with most
// good matches winning (reid::KeypointPipeline + reid::RatioTestGallery). Compiled in
// keypoint_methods.cpp; handed to reid_eval as an SpsRunner like the SPS methods.

#include <optional>
#include <string>
#include <vector>

#include "options.hpp"
#include "sps_methods.hpp"

namespace reid_eval {

/// The keypoint method names with their descriptions (what --help lists).
std::vector<MethodInfo> keypoint_method_list();
/// The method called `name` of keypoint_method_list(), or nothing. Applies to skeleton data and to
/// person crops alike (the skeleton is not used; without a mask the whole image is the person).
std::optional<SpsRunner> make_keypoint_method(const std::string& name);

}  // namespace reid_eval
