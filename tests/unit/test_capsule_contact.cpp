#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "worker/sim/dem/capsule_contact.hpp"

namespace longjump::sim::dem {
namespace {

TEST(CapsuleDisk, SideContactIsPerpendicularToTheSegment) {
  // Segment along x from (0,0) to (1,0), radius 0.1; disk of radius 0.05 centred at (0.3, 0.12).
  const auto c = capsule_disk_contact(0, 0, 1, 0, 0.1, 0.3, 0.12, 0.05);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap_m, 0.03, 1e-15);
  EXPECT_NEAR(c.normal_x, 0.0, 1e-15);
  EXPECT_NEAR(c.normal_y, 1.0, 1e-15);
  EXPECT_NEAR(c.point_x, 0.3, 1e-15);
  EXPECT_NEAR(c.along, 0.3, 1e-15);
}

TEST(CapsuleDisk, EndCapContactPointsFromTheEnd) {
  // Beyond b = (1, 0): a 3-4-5 offset from the end.
  const auto c = capsule_disk_contact(0, 0, 1, 0, 0.05, 1.03, 0.04, 0.01);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap_m, 0.06 - 0.05, 1e-15);
  EXPECT_NEAR(c.normal_x, 0.6, 1e-15);
  EXPECT_NEAR(c.normal_y, 0.8, 1e-15);
  EXPECT_EQ(c.along, 1.0);
}

TEST(CapsuleDisk, SeparatedDisksDoNotTouch) {
  EXPECT_FALSE(capsule_disk_contact(0, 0, 1, 0, 0.1, 0.5, 0.16, 0.05).touching);
  EXPECT_FALSE(capsule_disk_contact(0, 0, 1, 0, 0.1, -0.2, 0.0, 0.05).touching);
}

TEST(CapsuleDisk, RotationInvariant) {
  // The same configuration rotated by 37 degrees gives the same overlap and a rotated normal.
  const double a = 37.0 * std::numbers::pi / 180, c = std::cos(a), s = std::sin(a);
  const auto rot = [&](double x, double y) { return std::pair{c * x - s * y, s * x + c * y}; };
  const auto [bx, by] = rot(1, 0);
  const auto [px, py] = rot(0.3, 0.12);
  const auto r = capsule_disk_contact(0, 0, bx, by, 0.1, px, py, 0.05);
  ASSERT_TRUE(r.touching);
  EXPECT_NEAR(r.overlap_m, 0.03, 1e-14);
  EXPECT_NEAR(r.normal_x, -s, 1e-14);
  EXPECT_NEAR(r.normal_y, c, 1e-14);
}

TEST(CapsuleDisk, CentreOnTheAxisIsPushedOutPerpendicular) {
  const auto c = capsule_disk_contact(0, 0, 2, 0, 0.1, 1.0, 0.0, 0.05);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap_m, 0.15, 1e-15);
  EXPECT_NEAR(std::hypot(c.normal_x, c.normal_y), 1.0, 1e-15);
  EXPECT_NEAR(c.normal_x, 0.0, 1e-15);
}

}  // namespace
}  // namespace longjump::sim::dem
