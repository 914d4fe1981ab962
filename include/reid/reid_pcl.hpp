// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The PCL adapter of reid (link reid::pcl): PCD point clouds in (points and colours as Eigen, or the
// colour image, depth image and camera of an organised cloud). Only the adapter: include reid/reid.hpp
// as well for the rest of reid, or better the narrow headers you use. With PCL's 3D descriptors
// (PFH, PFHRGB, FPFH, SHOT, SHOTRGB) as references, and the PCD dataset kind.

#include "reid/datasets/pcd.hpp"
#include "reid/pcl/convert.hpp"
#include "reid/pcl/pcd.hpp"
#include "reid/pcl/pcd_header.hpp"
#include "reid/pcl/pfh_reference.hpp"
#include "reid/pcl/shot_reference.hpp"
