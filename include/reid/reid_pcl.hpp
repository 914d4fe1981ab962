// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#pragma once

// The PCL adapter of reid (link reid::pcl): PCD point clouds in (points and colours as Eigen, or the
// colour image, depth image and camera of an organised cloud). Only the adapter: include reid/reid.hpp
// as well for the rest of reid, or better the narrow headers you use. The 3D reference descriptors
// will join it here.

#include "reid/pcl/convert.hpp"
#include "reid/pcl/pcd.hpp"
#include "reid/pcl/pcd_header.hpp"
#include "reid/pcl/shot_reference.hpp"
