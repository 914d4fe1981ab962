// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// CloudGroundPlane on a real Kinect frame: pcl-five-people/five_people.pcd (read through PCL), whose
// README gives the floor (PCL's own people test uses it).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "reid/pcl/pcd.hpp"
#include "reid/pcm/cloud_ground_plane.hpp"
#include "support/five_people.hpp"

namespace {

TEST(CloudGroundPlane, FindsTheFivePeopleFloorOfTheReadme) {
  const std::filesystem::path file = std::filesystem::path(REID_DATA_DIR) / "pcl-five-people" / "five_people.pcd";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file;
  const auto pcd = reid::pcl::read_pcd(file);
  reid::pcm::CloudGroundPlane policy;
  policy.setting.max_depth = 8.f;  // the corridor runs to 9.8 m; the README's test stops at 8 m as well
  auto acc = policy.start<reid::KinectV1>();
  acc.add_points(pcd.points, Eigen::Vector3f(0.f, -1.f, 0.f));  // a level camera: up is -y
  const auto fit = acc.result();
  ASSERT_EQ(fit.quality, reid::pcm::PlaneQuality::kFitted);
  // The README's plane has its normal pointing down (+y); ours points up. Stated tolerance: 2 degrees
  // and 3 cm at the camera (real Kinect depth, floor points 2-8 m away, quantised coarsely far off).
  const Eigen::Vector3f readme_up = -reid::test::kFivePeopleFloorNormal.normalized();
  const float angle = std::acos(std::min(1.f, fit.plane.normal.dot(readme_up)));
  EXPECT_LT(angle, 2.f * 3.14159265f / 180.f) << fit.plane.normal.transpose();
  EXPECT_NEAR(fit.plane.offset, -reid::test::kFivePeopleFloorD / reid::test::kFivePeopleFloorNormal.norm(), 0.03f);
  // Points the README puts on the floor are on ours too: heights agree within 3 cm at 2-6 m.
  for (const float z : {2.f, 4.f, 6.f}) {
    // The README's floor point straight ahead at depth z: solve n . (0, y, z) + d = 0 for y.
    const Eigen::Vector3f& n = reid::test::kFivePeopleFloorNormal;
    const Eigen::Vector3f p(0.f, -(n.z() * z + reid::test::kFivePeopleFloorD) / n.y(), z);
    EXPECT_NEAR(fit.plane.height(p), 0.f, 0.03f) << "z = " << z;
  }
}

}  // namespace
