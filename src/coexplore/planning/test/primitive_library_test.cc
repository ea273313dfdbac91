#include "coexplore/planning/primitive_library.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace coexplore {
namespace {

void expect_throw_mentioning(const PrimitiveLibraryConfig& c, const std::string& word) {
  try {
    c.validate();
    ADD_FAILURE() << "no exception, expected one mentioning " << word;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(PrimitiveLibrary, PaperSimHas21PrimitivesAtTableIValues) {
  const PrimitiveLibrary lib(PrimitiveLibraryConfig::PaperSim());
  const auto fwd = lib.forward(RobotState::At({0, 0, 1}, 0.0));
  ASSERT_EQ(fwd.size(), 21u);
  double max_w = 0;
  bool has_straight = false;
  for (const auto& p : fwd) {
    EXPECT_DOUBLE_EQ(p.command().v_x, 0.75);
    EXPECT_EQ(p.kind(), PrimitiveKind::kForward);
    max_w = std::max(max_w, std::fabs(p.command().yaw_rate));
    has_straight |= p.command().yaw_rate == 0.0 && p.command().v_z == 0.0;
  }
  EXPECT_DOUBLE_EQ(max_w, 0.25);
  EXPECT_TRUE(has_straight);
}

TEST(PrimitiveLibrary, PaperHwHas15PrimitivesAt040) {
  const PrimitiveLibrary lib(PrimitiveLibraryConfig::Preset("paper_hw"));
  const auto fwd = lib.forward(RobotState{});
  ASSERT_EQ(fwd.size(), 15u);
  for (const auto& p : fwd) EXPECT_DOUBLE_EQ(p.command().v_x, 0.40);
  EXPECT_DOUBLE_EQ(std::fabs(fwd.front().command().yaw_rate), 0.25);
}

TEST(PrimitiveLibrary, ForwardOrderIsYawFastest) {
  const PrimitiveLibraryConfig c = PrimitiveLibraryConfig::PaperSim();
  const auto fwd = PrimitiveLibrary(c).forward(RobotState{});
  for (size_t iz = 0; iz < c.vertical_speeds.size(); ++iz)
    for (size_t iw = 0; iw < c.yaw_rates.size(); ++iw) {
      const auto& p = fwd[iz * c.yaw_rates.size() + iw];
      EXPECT_EQ(p.command().yaw_rate, c.yaw_rates[iw]);
      EXPECT_EQ(p.command().v_z, c.vertical_speeds[iz]);
    }
}

TEST(PrimitiveLibrary, FallbacksTurnInPlaceAndHover) {
  const PrimitiveLibrary lib(PrimitiveLibraryConfig::PaperSim());
  RobotState s = RobotState::At({0, 0, 1}, 0.2);
  auto turns = lib.turn_in_place(s);
  ASSERT_EQ(turns.size(), 2u);
  EXPECT_GT(turns[0].command().yaw_rate, 0.0);  // at rest: left first
  EXPECT_LT(turns[1].command().yaw_rate, 0.0);
  for (const auto& t : turns) {
    EXPECT_EQ(t.kind(), PrimitiveKind::kTurnInPlace);
    EXPECT_LT((t.end_state().position - s.position).norm(), 1e-15);
    EXPECT_NE(t.end_state().yaw, s.yaw);
  }
  s.yaw_rate = -0.1;
  EXPECT_LT(lib.turn_in_place(s)[0].command().yaw_rate, 0.0);  // keeps turning right
  s.v_x = 0.75;
  const MotionPrimitive h = lib.hover(s);
  EXPECT_EQ(h.kind(), PrimitiveKind::kHover);
  EXPECT_EQ(h.end_state().v_x, 0.0);
  EXPECT_EQ(h.end_state().yaw_rate, 0.0);
  // Braking from 0.75 m/s over the 0.5 s blend covers 0.75 * 0.5 / 2 m.
  EXPECT_NEAR((h.end_state().position - s.position).norm(), 0.1875, 1e-3);
}

// The states a flight passes through stay well within the start bound: from
// rest, replanning from the reference state at blend and period offsets
// through every kind of primitive in turn never reaches half of it.
TEST(PrimitiveLibrary, FlownStatesStayWithinTheStartBound) {
  for (const PrimitiveLibraryConfig& config : {PrimitiveLibraryConfig::PaperSim(), PrimitiveLibraryConfig::PaperHw()}) {
    const PrimitiveLibrary lib(config);
    PrimitiveLibraryConfig half = config;  // the bound of a library twice as slow: half of ours
    half.v_max /= 2;
    for (double& v : half.vertical_speeds) v /= 2;
    for (double& w : half.yaw_rates) w /= 2;
    half.turn_yaw_rate /= 2;
    const PrimitiveLibrary tight(half);
    RobotState s = RobotState::At({0, 0, 1}, 0.0);
    const double offsets[] = {0.1, 0.25, 0.4, 0.5, 1.0, 2.0};
    for (int step = 0; step < 300; ++step) {
      std::vector<MotionPrimitive> all = lib.forward(s);
      for (MotionPrimitive& p : lib.turn_in_place(s)) all.push_back(std::move(p));
      all.push_back(lib.hover(s));
      const MotionPrimitive& p = all[(step * 7) % all.size()];
      s = p.state_at(offsets[step % 6]);
      EXPECT_NO_THROW(tight.check_start(s)) << step;
    }
  }
}

TEST(PrimitiveLibrary, ValidationNamesTheBadValue) {
  PrimitiveLibraryConfig c = PrimitiveLibraryConfig::PaperSim();
  c.yaw_rates.clear();
  expect_throw_mentioning(c, "yaw_rates");
  c = PrimitiveLibraryConfig::PaperSim();
  c.vertical_speeds.clear();
  expect_throw_mentioning(c, "vertical_speeds");
  c = PrimitiveLibraryConfig::PaperSim();
  c.v_max = 0.0;
  expect_throw_mentioning(c, "v_max");
  c.v_max = -0.5;
  expect_throw_mentioning(c, "-0.5");
  c = PrimitiveLibraryConfig::PaperSim();
  c.duration = -1.0;
  expect_throw_mentioning(c, "duration");
  c = PrimitiveLibraryConfig::PaperSim();
  c.sample_step = 0.0;
  expect_throw_mentioning(c, "sample_step");
  c = PrimitiveLibraryConfig::PaperSim();
  c.turn_yaw_rate = 0.0;
  expect_throw_mentioning(c, "turn_yaw_rate");
  c = PrimitiveLibraryConfig::PaperSim();
  c.blend_time = 5.0;
  expect_throw_mentioning(c, "blend_time");
  c = PrimitiveLibraryConfig::PaperSim();
  c.yaw_rates = {0.1, 0.1};
  expect_throw_mentioning(c, "duplicate");
  c = PrimitiveLibraryConfig::PaperSim();
  c.vertical_speeds = {NAN};
  expect_throw_mentioning(c, "vertical_speeds");
  EXPECT_THROW(PrimitiveLibraryConfig::Preset("paper_sim2"), std::invalid_argument);
  c = PrimitiveLibraryConfig::PaperSim();
  c.v_max = 0.0;
  EXPECT_THROW(PrimitiveLibrary{c}, std::invalid_argument);
}

}  // namespace
}  // namespace coexplore
