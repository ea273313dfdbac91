// The pose stream: exact samples at their stamps, lerp + slerp between them,
// the outside / gap rules and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "coexplore/io/pose_stream.h"

namespace coexplore {
namespace {

Eigen::Quaterniond about_z(double deg) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ())); }

StampedPose sample(double t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return make_stamped_pose(t, p, q.x(), q.y(), q.z(), q.w());
}

TEST(PoseStream, SampleStampsGiveTheSamplesBitForBit) {
  const PoseStream s({sample(1.0, {0.1, 0.2, 0.3}, about_z(17)), sample(1.1, {0.4, 0.5, 0.6}, about_z(33)),
                      sample(1.25, {1, 2, 3}, about_z(-40))});
  for (const StampedPose& p : s.samples()) {
    const auto got = s.at(p.t, 0.0);
    ASSERT_TRUE(got);
    EXPECT_EQ(got->position, p.position);
    EXPECT_EQ(got->orientation.coeffs(), p.orientation.coeffs());
  }
}

TEST(PoseStream, LinearInPositionSlerpInOrientation) {
  const PoseStream s({sample(0.0, {0, 0, 0}, about_z(0)), sample(2.0, {2, -4, 6}, about_z(90))});
  const auto p = s.at(0.5, 1.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR((p->position - Eigen::Vector3d(0.5, -1, 1.5)).norm(), 0, 1e-15);
  // A quarter of the way: 22.5 degrees about z (slerp is uniform in angle).
  EXPECT_NEAR(p->orientation.angularDistance(about_z(22.5)), 0, 1e-12);
  EXPECT_DOUBLE_EQ(p->t, 0.5);
}

TEST(PoseStream, SlerpTakesTheShorterArcWhateverTheQuaternionSign) {
  const Eigen::Quaterniond q = about_z(10);
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());  // the same rotation
  const PoseStream s({sample(0.0, {0, 0, 0}, about_z(0)), sample(1.0, {0, 0, 0}, minus_q)});
  EXPECT_NEAR(s.at(0.5, 1.0)->orientation.angularDistance(about_z(5)), 0, 1e-12);
}

TEST(PoseStream, OutsideTheStreamAndBeyondTheGapHaveNoPose) {
  const PoseStream s({sample(10.0, {0, 0, 0}, about_z(0)), sample(11.0, {1, 0, 0}, about_z(0))});
  EXPECT_EQ(s.miss(9.999, 1.0), PoseMiss::kOutside);
  EXPECT_EQ(s.miss(11.001, 1.0), PoseMiss::kOutside);
  EXPECT_EQ(s.miss(10.5, 0.05), PoseMiss::kGap);  // 0.5 s from either sample
  EXPECT_FALSE(s.at(10.5, 0.05));
  EXPECT_EQ(s.miss(10.04, 0.05), PoseMiss::kNone);
  EXPECT_EQ(s.miss(10.96, 0.05), PoseMiss::kNone);
  EXPECT_EQ(s.miss(11.0, 0.0), PoseMiss::kNone);
  EXPECT_NEAR(s.at(10.96, 0.05)->position.x(), 0.96, 1e-12);
  EXPECT_EQ(PoseStream().miss(0.0, 1.0), PoseMiss::kOutside);
}

TEST(PoseStream, NeighboursForFiniteDifferences) {
  const PoseStream s({sample(0.0, {0, 0, 0}, about_z(0)), sample(1.0, {1, 0, 0}, about_z(0)),
                      sample(2.0, {2, 0, 0}, about_z(0))});
  EXPECT_EQ(s.neighbours(1.0, 0.5), std::make_pair(size_t{0}, size_t{2}));  // central at a sample
  EXPECT_EQ(s.neighbours(1.5, 0.5), std::make_pair(size_t{1}, size_t{2}));
  EXPECT_EQ(s.neighbours(0.0, 0.5), std::make_pair(size_t{0}, size_t{1}));  // one-sided at the ends
  EXPECT_EQ(s.neighbours(2.0, 0.5), std::make_pair(size_t{1}, size_t{2}));
  EXPECT_THROW(s.neighbours(2.5, 0.5), std::invalid_argument);
}

// A 20 Hz stream with a 2 s dropout after t = 0.1 and an isolated sample
// at 5: a neighbour across a dropout is never used.
TEST(PoseStream, NeighboursAcrossADropoutAreNotUsed) {
  std::vector<StampedPose> v;
  for (double t : {0.0, 0.05, 0.1, 2.1, 2.15, 5.0}) v.push_back(sample(t, {t, 0, 0}, about_z(0)));
  const PoseStream s(v);
  const double gap = 0.05;
  EXPECT_EQ(s.neighbours(0.07, gap), std::make_pair(size_t{1}, size_t{2}));  // inside the covered stretch
  EXPECT_EQ(s.neighbours(0.12, gap), std::make_pair(size_t{1}, size_t{2}));  // after 0.1: backwards, not to 2.1
  EXPECT_EQ(s.neighbours(0.1, gap), std::make_pair(size_t{1}, size_t{2}));   // at 0.1: one-sided
  EXPECT_EQ(s.neighbours(2.08, gap), std::make_pair(size_t{3}, size_t{4}));  // before 2.1: forwards
  EXPECT_EQ(s.neighbours(2.15, gap), std::make_pair(size_t{3}, size_t{4}));
  EXPECT_EQ(s.neighbours(5.0, gap), std::make_pair(size_t{5}, size_t{5}));   // isolated: no difference
  EXPECT_EQ(s.neighbours(0.12, 1.0), std::make_pair(size_t{2}, size_t{3}));  // a wider gap bridges it
}

TEST(PoseStream, RejectsUnsortedRepeatedAndNonFiniteStamps) {
  EXPECT_THROW(PoseStream({sample(1.0, {0, 0, 0}, about_z(0)), sample(0.5, {0, 0, 0}, about_z(0))}),
               std::invalid_argument);
  EXPECT_THROW(PoseStream({sample(1.0, {0, 0, 0}, about_z(0)), sample(1.0, {0, 0, 0}, about_z(0))}),
               std::invalid_argument);
  StampedPose bad = sample(2.0, {0, 0, 0}, about_z(0));
  bad.t = NAN;
  EXPECT_THROW(PoseStream({bad}), std::invalid_argument);
  // Stamps whose difference overflows: halfway between them would interpolate to NaN.
  try {
    PoseStream({sample(-1.7e308, {0, 0, 0}, about_z(0)), sample(1.7e308, {1, 0, 0}, about_z(0))});
    ADD_FAILURE() << "stamps 3.4e308 apart accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "pose 1: time stamp 1.7e+308 is too far from the one before (-1.7e+308)");
  }
  const PoseStream wide({sample(-8e307, {0, 0, 0}, about_z(0)), sample(8e307, {2, 0, 0}, about_z(0))});
  EXPECT_EQ(wide.at(0.0, INFINITY)->position, Eigen::Vector3d(1, 0, 0));
}

TEST(MakeStampedPose, NormalisesRoundedQuaternionsAndRejectsBadOnes) {
  // TUM's 4 decimals: normalised.
  const StampedPose p = make_stamped_pose(0, {1, 2, 3}, 0.0, 0.0, 0.7071, 0.7071);
  EXPECT_NEAR(p.orientation.norm(), 1.0, 1e-15);
  EXPECT_NEAR(p.orientation.angularDistance(about_z(90)), 0, 1e-12);
  const Eigen::Isometry3d iso = p.isometry();
  EXPECT_NEAR((iso * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), 0, 1e-12);
  EXPECT_THROW(make_stamped_pose(0, {0, 0, 0}, 0, 0, 0, 2.0), std::invalid_argument);  // norm 2
  EXPECT_THROW(make_stamped_pose(0, {0, 0, 0}, 0, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(make_stamped_pose(0, {0, NAN, 0}, 0, 0, 0, 1), std::invalid_argument);
  EXPECT_THROW(make_stamped_pose(INFINITY, {0, 0, 0}, 0, 0, 0, 1), std::invalid_argument);
  EXPECT_THROW(make_stamped_pose(0, {0, 0, 0}, NAN, 0, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace coexplore
