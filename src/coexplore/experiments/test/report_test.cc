// The claim rules: their thresholds, each verdict and each threshold's
// boundary on made-up group statistics, and the claims of the committed
// studies (docs/results) judged again from their aggregates.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <string>
#include <vector>

#include "coexplore/base/test/test_util.h"
#include "coexplore/experiments/claims.h"
#include "coexplore/experiments/report.h"
#include "coexplore/experiments/test/committed_study.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;

constexpr double kDuration = 100;  // seconds of the made-up trials

const ClaimRule& rule(const std::string& id) {
  for (const auto& r : claim_rules())
    if (r.id == id) return r;
  throw std::out_of_range(id);
}

// A made-up group: both entropies fall from 1000 bits by the given reductions
// at t = 1 s and stay there, so a reduction at any later second, and the
// whole-curve mean reduction (up to the factor 100/101), is the given one.
GroupStats group(const std::string& env, const std::string& objective, double roi_reduction = 100,
                 double map_reduction = 100) {
  GroupStats g;
  g.env = env;
  g.objective = objective;
  g.trials = 3;
  for (int t = 0; t <= kDuration; ++t) {
    g.t.push_back(t);
    g.roi_mean.push_back(t == 0 ? 1000 : 1000 - roi_reduction);
    g.map_mean.push_back(t == 0 ? 1000 : 1000 - map_reduction);
  }
  g.roi_std = g.map_std = std::vector<double>(g.t.size(), 0.0);
  g.time_in_roi_fraction.mean = 0.5;
  g.early_occluded_distance_m.mean = 5;
  g.plan_ms.mean = 1;
  return g;
}

// Two environments, every objective, all quantities equal.
std::vector<GroupStats> study() {
  std::vector<GroupStats> gs;
  for (const char* env : {"a", "b"})
    for (const char* o : {"csqmi", "roi_csqmi", "oavi"}) gs.push_back(group(env, o));
  return gs;
}

GroupStats& find(std::vector<GroupStats>& gs, const std::string& env, const std::string& objective) {
  for (auto& g : gs)
    if (g.env == env && g.objective == objective) return g;
  throw std::out_of_range(env + "/" + objective);
}

// Sets a quantity of `objective` in every environment.
template <class F>
void set_all(std::vector<GroupStats>& gs, const std::string& objective, F f) {
  for (auto& g : gs)
    if (g.objective == objective) f(g);
}

Verdict verdict(const std::string& id, const std::vector<GroupStats>& gs) {
  return check_claim(rule(id), gs, kDuration).verdict;
}

TEST(ClaimRules, ThresholdsAreTheHalfToTwiceBandsOfTheStatedSizes) {
  EXPECT_EQ(rule("roi_3x").reproduced_min, 2.0);
  EXPECT_EQ(rule("roi_3x").reproduced_max, 5.0);
  EXPECT_EQ(rule("roi_3x").direction_above, 1.0);
  EXPECT_DOUBLE_EQ(rule("oavi_map_56").reproduced_min, 0.28);
  EXPECT_DOUBLE_EQ(rule("oavi_map_56").reproduced_max, 1.12);
  EXPECT_EQ(rule("oavi_map_56").direction_above, 0.0);
  EXPECT_EQ(rule("planning_times_close").reproduced_max, 2.0);
  // python/hardware_comparison.py's bands follow from the same rule.
  EXPECT_EQ(ratio_band(2).min, 1.5);
  EXPECT_EQ(ratio_band(2).max, 3.0);
  EXPECT_EQ(ratio_band(4).min, 2.5);
  EXPECT_EQ(ratio_band(4).max, 7.0);
  EXPECT_EQ(excess_band(0.75).min, 0.375);
  EXPECT_EQ(excess_band(0.75).max, 1.5);
}

TEST(ClaimRules, TheRulesTextShowsEveryThreshold) {
  EXPECT_EQ(describe(rule("roi_3x"), 600).reproduced, "each in [2, 5]");
  EXPECT_EQ(describe(rule("roi_3x"), 600).direction, "each > 1");
  EXPECT_NE(describe(rule("roi_3x"), 600).quantity.find("at t = 60 s"), std::string::npos);
  EXPECT_NE(describe(rule("roi_3x"), 30).quantity.find("at the end (t = 30 s)"), std::string::npos);
  EXPECT_EQ(describe(rule("oavi_map_56"), 600).reproduced, "in [+28%, +112%]");
  EXPECT_EQ(describe(rule("oavi_map_56"), 600).direction, "> 0%");
  EXPECT_EQ(describe(rule("planning_times_close"), 600).reproduced, "<= 2");
  EXPECT_EQ(describe(rule("roi_csqmi_beats_oavi"), 600).reproduced, "ROI-CSQMI <= OAVI");
  EXPECT_EQ(describe(rule("stays_in_roi"), 600).reproduced, "ROI-CSQMI > OAVI");
  EXPECT_EQ(describe(rule("oavi_nearest_first"), 600).reproduced, "OAVI < ROI-CSQMI");
  EXPECT_EQ(describe(rule("csqmi_map_fastest"), 600).reproduced, "CSQMI's largest in every environment");
}

TEST(ClaimRules, RoiSpeedRatioBandAndItsEdges) {
  auto with = [](double roi_csqmi, double oavi) {
    auto gs = study();  // CSQMI reduces 100 bits
    set_all(gs, "roi_csqmi", [&](GroupStats& g) { g = group(g.env, g.objective, 100 * roi_csqmi); });
    set_all(gs, "oavi", [&](GroupStats& g) { g = group(g.env, g.objective, 100 * oavi); });
    return verdict("roi_3x", gs);
  };
  EXPECT_EQ(with(3, 3), Verdict::kReproduced);
  EXPECT_EQ(with(2, 5), Verdict::kReproduced);  // both edges are inside
  EXPECT_EQ(with(1.999, 3), Verdict::kDirectionOnly);
  EXPECT_EQ(with(3, 5.001), Verdict::kDirectionOnly);
  EXPECT_EQ(with(6, 6), Verdict::kDirectionOnly);
  EXPECT_EQ(with(1.001, 6), Verdict::kDirectionOnly);
  EXPECT_EQ(with(1, 3), Verdict::kNotReproduced);  // direction needs > 1
  EXPECT_EQ(with(0.5, 0.5), Verdict::kNotReproduced);
}

TEST(ClaimRules, MapExcessBandAndItsEdges) {
  auto with = [](double excess) {
    auto gs = study();  // ROI-CSQMI reduces 100 bits
    set_all(gs, "oavi", [&](GroupStats& g) { g = group(g.env, g.objective, 100, 100 * (1 + excess)); });
    return check_claim(rule("oavi_map_56"), gs, kDuration);
  };
  EXPECT_EQ(with(0.56).verdict, Verdict::kReproduced);
  EXPECT_EQ(with(0.56).ours, "+56% (a: +0.56; b: +0.56; )");
  EXPECT_EQ(with(0.28 + 1e-9).verdict, Verdict::kReproduced);
  EXPECT_EQ(with(1.12 - 1e-9).verdict, Verdict::kReproduced);
  EXPECT_EQ(with(0.28 - 1e-6).verdict, Verdict::kDirectionOnly);
  EXPECT_EQ(with(1.12 + 1e-6).verdict, Verdict::kDirectionOnly);
  EXPECT_EQ(with(1e-6).verdict, Verdict::kDirectionOnly);
  EXPECT_EQ(with(0).verdict, Verdict::kNotReproduced);  // direction needs > 0
  EXPECT_EQ(with(-0.2).verdict, Verdict::kNotReproduced);
}

TEST(ClaimRules, CsqmiFastestEverywhereOnAverageOrNot) {
  auto gs = study();
  set_all(gs, "csqmi", [](GroupStats& g) { g = group(g.env, g.objective, 100, 300); });
  set_all(gs, "oavi", [](GroupStats& g) { g = group(g.env, g.objective, 100, 200); });
  EXPECT_EQ(verdict("csqmi_map_fastest", gs), Verdict::kReproduced);
  find(gs, "b", "oavi") = group("b", "oavi", 100, 350);  // OAVI ahead in b, CSQMI still on average
  EXPECT_EQ(verdict("csqmi_map_fastest", gs), Verdict::kDirectionOnly);
  find(gs, "b", "oavi") = group("b", "oavi", 100, 300);  // a tie is not "largest"
  EXPECT_EQ(verdict("csqmi_map_fastest", gs), Verdict::kDirectionOnly);
  find(gs, "a", "oavi") = group("a", "oavi", 100, 400);
  EXPECT_EQ(verdict("csqmi_map_fastest", gs), Verdict::kNotReproduced);
  EXPECT_EQ(check_claim(rule("csqmi_map_fastest"), gs, kDuration).ours,
            "mean reductions CSQMI 297, ROI-CSQMI 99, OAVI 347 bits; CSQMI largest in 0/2 environments "
            "(at 100 s: CSQMI 300, ROI-CSQMI 100, OAVI 350)");
}

TEST(ClaimRules, OrdersAndWhetherTiesCount) {
  auto gs = study();  // all equal: only "at most" holds
  EXPECT_EQ(verdict("roi_csqmi_beats_oavi", gs), Verdict::kReproduced);
  EXPECT_EQ(verdict("stays_in_roi", gs), Verdict::kNotReproduced);
  EXPECT_EQ(verdict("oavi_nearest_first", gs), Verdict::kNotReproduced);
  set_all(gs, "roi_csqmi", [](GroupStats& g) { g = group(g.env, g.objective, 99.99); });  // more ROI entropy left
  EXPECT_EQ(verdict("roi_csqmi_beats_oavi", gs), Verdict::kNotReproduced);
  set_all(gs, "roi_csqmi", [](GroupStats& g) { g.time_in_roi_fraction.mean = 0.5001; });
  EXPECT_EQ(verdict("stays_in_roi", gs), Verdict::kReproduced);
  set_all(gs, "oavi", [](GroupStats& g) { g.early_occluded_distance_m.mean = 4.999; });
  EXPECT_EQ(verdict("oavi_nearest_first", gs), Verdict::kReproduced);
  EXPECT_EQ(check_claim(rule("oavi_nearest_first"), gs, kDuration).ours, "OAVI 5.00 m, ROI-CSQMI 5.00 m");
}

TEST(ClaimRules, PlanningTimesWithinTwiceEachOther) {
  auto gs = study();
  set_all(gs, "oavi", [](GroupStats& g) { g.plan_ms.mean = 2; });
  EXPECT_EQ(verdict("planning_times_close", gs), Verdict::kReproduced);  // 2 / 1 is inside
  EXPECT_EQ(check_claim(rule("planning_times_close"), gs, kDuration).ours,
            "csqmi 1.00 ms; oavi 2.00 ms; roi_csqmi 1.00 ms; ");
  set_all(gs, "oavi", [](GroupStats& g) { g.plan_ms.mean = 2.001; });
  EXPECT_EQ(verdict("planning_times_close", gs), Verdict::kNotReproduced);
}

TEST(ClaimRules, ObjectivesAStudyLacksMakeARuleUntestable) {
  std::vector<GroupStats> gs = {group("a", "csqmi"), group("a", "oavi"), group("b", "roi_csqmi")};
  gs.push_back(group("b", "oavi"));
  gs.back().trials = 0;  // a group without finished trials counts as missing
  for (const auto& c : check_claims(gs, kDuration)) {
    if (c.id == "planning_times_close") {
      EXPECT_EQ(c.verdict, Verdict::kReproduced);
    } else {
      EXPECT_EQ(c.verdict, Verdict::kNotTestable) << c.id;
      EXPECT_EQ(c.ours, "") << c.id;
    }
  }
  EXPECT_EQ(check_claims({group("a", "csqmi")}, kDuration).back().verdict, Verdict::kNotTestable);
}

// The committed study's report.md, written again from its aggregates: the
// same claims, numbers and verdicts, and the rule column names the rule.
void expect_committed_claims(const std::string& name) {
  const fs::path dir = fs::path(COEXPLORE_SOURCE_DIR) / "docs/results" / name;
  const testing::CommittedStudy s = testing::read_committed_study(dir);
  const testing::TempDir out;
  write_report(out.path(), s.plan, s.groups, check_claims(s.groups, s.plan.duration_s), s.trials, "");
  const std::string report = testing::read_text(out / "report.md");
  const auto ours = testing::markdown_table(report, "| claim |");
  const auto committed = testing::markdown_table(testing::read_text(dir / "report.md"), "| claim |");
  ASSERT_EQ(ours.size(), claim_rules().size());
  ASSERT_EQ(committed.size(), ours.size());
  for (size_t i = 0; i < ours.size(); ++i) {
    ASSERT_EQ(ours[i].size(), 5u);
    for (size_t k = 0; k < 4; ++k) EXPECT_EQ(ours[i][k], committed[i][k]) << name << " claim " << i << " column " << k;
    EXPECT_EQ(ours[i][4], claim_rules()[i].id);
  }
  const auto rules = testing::markdown_table(report, "| rule |");
  ASSERT_EQ(rules.size(), claim_rules().size());
  for (size_t i = 0; i < rules.size(); ++i) EXPECT_EQ(rules[i][0], claim_rules()[i].id);
}

// Claim 5 both ways, per environment, from the committed study's mean curves.
TEST(Report, PrintsClaimFiveAsMoreReductionAndAsLowerFinalEntropy) {
  const fs::path dir = fs::path(COEXPLORE_SOURCE_DIR) / "docs/results/paper_sim";
  const testing::CommittedStudy s = testing::read_committed_study(dir);
  const testing::TempDir out;
  write_report(out.path(), s.plan, s.groups, check_claims(s.groups, s.plan.duration_s), s.trials, "");
  const auto rows = testing::markdown_table(testing::read_text(out / "report.md"), "| environment |");
  ASSERT_EQ(rows.size(), s.plan.environments.size());
  auto curve = [&](const std::string& env, const std::string& objective) {
    for (const GroupStats& g : s.groups)
      if (g.env == env && g.objective == objective) return g.map_mean;
    ADD_FAILURE() << env << " " << objective;
    return std::vector<double>{};
  };
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string& env = s.plan.environments[i];
    ASSERT_EQ(rows[i].size(), 3u);
    EXPECT_EQ(rows[i][0], env);
    const std::vector<double> o = curve(env, "oavi"), r = curve(env, "roi_csqmi");
    EXPECT_EQ(rows[i][1], fmt::format("{:+.0f}%", 100.0 * ((o.front() - o.back()) / (r.front() - r.back()) - 1.0)));
    EXPECT_EQ(rows[i][2], fmt::format("{:.1f}%", 100.0 * (1.0 - o.back() / r.back())));
  }
}

TEST(ClaimRules, CommittedSimulationStudyKeepsItsVerdicts) { expect_committed_claims("paper_sim"); }
TEST(ClaimRules, CommittedWholeBoxStudyKeepsItsVerdicts) { expect_committed_claims("paper_sim_whole_box"); }
TEST(ClaimRules, CommittedHardwareSettingStudyKeepsItsVerdicts) { expect_committed_claims("paper_hw"); }
TEST(ClaimRules, CommittedUnseenRoomsStudyKeepsItsVerdicts) { expect_committed_claims("unseen_rooms"); }

// Each environment's figure is linked by a file name without ':' (python/study_figures.py
// writes "cave:7" as fig_entropy_cave_7.png), and the committed study holds each one.
TEST(Report, LinksEachEnvironmentsFigureByAFileNameWithoutAColon) {
  const fs::path dir = fs::path(COEXPLORE_SOURCE_DIR) / "docs/results/unseen_rooms";
  const testing::CommittedStudy s = testing::read_committed_study(dir);
  ASSERT_NE(std::find(s.plan.environments.begin(), s.plan.environments.end(), "cave:7"), s.plan.environments.end());
  const testing::TempDir out;
  write_report(out.path(), s.plan, s.groups, check_claims(s.groups, s.plan.duration_s), s.trials, "");
  const std::string report = testing::read_text(out / "report.md");
  int links = 0;
  for (size_t at = report.find("![entropy]("); at != std::string::npos; at = report.find("![entropy](", at + 1)) {
    const size_t begin = at + 11, end = report.find(')', begin);
    const std::string name = report.substr(begin, end - begin);
    EXPECT_EQ(name.find(':'), std::string::npos) << name;
    EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
    ++links;
  }
  EXPECT_EQ(links, int(s.plan.environments.size()));
  EXPECT_NE(report.find("![entropy](fig_entropy_cave_7.png)"), std::string::npos);
}

}  // namespace
}  // namespace coexplore
