// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
// PCM Sec. VIII's front-facing filter (reid/opencv/face_filter.hpp) on the real Kinect frame of
// pcl-five-people: five people walking away from the camera, so every one shows the back and the
// filter must refuse them all. The frame has no skeleton: each person is cut out of the cloud
// (tests/support/five_people.hpp) and the head placed at the centroid of the person's points within
// a head (0.25 m) of the top (height above the README's floor). The colour image and the camera come
// from the organised cloud (reid::pcl::pcd_images). Here because the PCD reader needs PCL.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "reid/core/joint_sets/kinect_v1.hpp"
#include "reid/opencv/face_filter.hpp"
#include "reid/pcl/pcd.hpp"
#include "support/five_people.hpp"
#include "test_support.hpp"

namespace {

/// The head's centre of a person cut out of five_people.pcd (see the top of this file).
Eigen::Vector3f head_of(const reid::Cloud& person) {
  float top = -1e9f;
  for (const auto& p : person.points) top = std::max(top, reid::test::five_people_height(p));
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int n = 0;
  for (const auto& p : person.points)
    if (reid::test::five_people_height(p) > top - 0.25f) {
      sum += p;
      ++n;
    }
  return sum / static_cast<float>(std::max(n, 1));
}

}  // namespace

TEST(FaceFilter, EveryoneOfTheRealFivePeopleWalkingAwayIsRefused) {
  const std::filesystem::path pcd = reid::test::data_dir() / "pcl-five-people" / "five_people.pcd";
  REID_REQUIRE_DATA(std::filesystem::path(reid::opencv::kFrontalFaceCascade));
  REID_REQUIRE_DATA(pcd);
  const auto cloud = reid::pcl::read_pcd(pcd);
  const auto im = reid::pcl::pcd_images(cloud);
  ASSERT_FALSE(im.colour.empty());
  const auto people = reid::test::five_people_segmented(pcd);
  ASSERT_EQ(people.size(), 5u);
  const reid::opencv::FaceDetector d;
  int no_face = 0, too_far = 0;
  for (std::size_t k = 0; k < people.size(); ++k) {
    const Eigen::Vector3f head = head_of(people[k]);
    const reid::opencv::FaceVerdict v = d.check(im.colour.view(), im.camera, head);
    EXPECT_FALSE(v.front_facing()) << "person " << k << " at " << head.z() << " m";
    // Backs are seen (no face), or the head is too small for the cascade (a far person).
    EXPECT_TRUE(v.status == reid::Status::kNotFrontFacing || v.status == reid::Status::kPersonTooFar)
        << "person " << k << ": " << reid::to_string(v.status);
    no_face += v.status == reid::Status::kNotFrontFacing ? 1 : 0;
    too_far += v.status == reid::Status::kPersonTooFar ? 1 : 0;
  }
  // The four within 2.7 m show their backs (one a profile: the reason for min_neighbours = 5); the one
  // at 6 m has a 21 px head, too small for the cascade even upscaled twice.
  EXPECT_EQ(no_face, 4);
  EXPECT_EQ(too_far, 1);
  RecordProperty("no_face", no_face);
  RecordProperty("too_far", too_far);
}
