// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The OpenCV adapters of reid (link reid::opencv): image conversions, ORB on local patches,
// the OpenCV reference descriptors, the CMC plot. Only the adapters and what they need: include
// reid/reid.hpp as well for the rest of reid, or better the narrow headers you use (each include of
// reid/reid.hpp costs seconds of compile time; see benchmarks/README.md, "Compile time").

#include "reid/datasets/biwi.hpp"
#include "reid/datasets/crops.hpp"
#include "reid/datasets/frames.hpp"
#include "reid/datasets/iaslab.hpp"
#include "reid/opencv/convert.hpp"
#include "reid/opencv/face_filter.hpp"
#include "reid/opencv/image_io.hpp"
#include "reid/opencv/orb.hpp"
#include "reid/opencv/plot.hpp"
#include "reid/opencv/reference/orb.hpp"
#include "reid/opencv/reference/sift.hpp"
#include "reid/opencv/sift.hpp"
#include "reid/opencv/sift_detector.hpp"
