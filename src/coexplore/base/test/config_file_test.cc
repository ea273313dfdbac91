// The one error format of config reading, "FILE:LINE: section.key: problem",
// asserted exactly for each kind of mistake.
#include <gtest/gtest.h>

#include <functional>

#include "coexplore/base/config_file.h"
#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::TempDir;
using testing::write_text;

// The message of the ConfigError fn() throws.
std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    const std::invalid_argument& base = e;  // callers catch it as this
    return base.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
  return "no error";
}

class ConfigFileTest : public ::testing::Test {
 protected:
  // Writes `text` to c.yaml and returns its path as messages spell it.
  std::string write(const std::string& text) {
    write_text(dir / "c.yaml", text);
    return (dir / "c.yaml").string();
  }
  TempDir dir;
};

TEST_F(ConfigFileTest, UnknownKeyNamesTheKeyAndItsLine) {
  const std::string f = write("grid:\n  min: [0, 0, 0]\n  mx: [1, 1, 1]\n");
  EXPECT_EQ(error_of([&] { ConfigFile(f).section("grid").check_keys({"min", "max", "resolution"}); }),
            f + ":3: grid.mx: unknown key (allowed: min, max, resolution)");
  write("robot:\n  occupancy: {p_hit: 0.7, p_hot: 0.4}\n");
  EXPECT_EQ(error_of([&] { ConfigFile(f).section("robot").child("occupancy").check_keys({"p_hit", "p_miss"}); }),
            f + ":2: robot.occupancy.p_hot: unknown key (allowed: p_hit, p_miss)");
}

TEST_F(ConfigFileTest, UnknownTopLevelKey) {
  const std::string f = write("grid: {}\n\nplanner: {}\n");
  ConfigFile file(f);
  file.section("grid");
  file.allow("study");
  EXPECT_EQ(error_of([&] { file.finish(); }), f + ":3: planner: unknown top-level key (known: grid, study)");
}

TEST_F(ConfigFileTest, WrongTypes) {
  const std::string f = write("robot:\n  max_range: far\nname: {a: 1}\nmesh: [a, b]\nseeds: 1.5\nok: maybe\n");
  ConfigFile file(f);
  const ConfigSection top = file.top_level();
  EXPECT_EQ(error_of([&] { file.section("robot").get("max_range", 5.0); }),
            f + ":2: robot.max_range: expected a number, got 'far'");
  EXPECT_EQ(error_of([&] { top.get<std::string>("name", ""); }), f + ":3: name: expected a string, got a map");
  EXPECT_EQ(error_of([&] { top.required<std::string>("mesh"); }), f + ":4: mesh: expected a string, got a list");
  EXPECT_EQ(error_of([&] { top.get("seeds", 1); }), f + ":5: seeds: expected an integer, got '1.5'");
  EXPECT_EQ(error_of([&] { top.get("ok", true); }), f + ":6: ok: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of([&] { top.get("mesh", 1.0); }), f + ":4: mesh: expected a number, got a list");
}

TEST_F(ConfigFileTest, ListElementsAreLocatedOnTheirOwnLine) {
  const std::string f = write("primitives:\n  yaw_rates:\n    - 0.1\n    - x\n  v: 3\n");
  const ConfigSection p = ConfigFile(f).section("primitives");
  EXPECT_EQ(error_of([&] { p.get("yaw_rates", std::vector<double>{}); }),
            f + ":4: primitives.yaw_rates: expected a number, got 'x'");
  EXPECT_EQ(error_of([&] { p.get("v", std::vector<double>{}); }),
            f + ":5: primitives.v: expected a list of numbers, got '3'");
}

TEST_F(ConfigFileTest, MissingRequiredKeyPointsAtItsSection) {
  const std::string f = write("name: room\nbox:\n  max: [1, 2, 3]\n");
  ConfigFile file(f);
  EXPECT_EQ(error_of([&] { file.section("box").vector3("min"); }), f + ":2: box.min: missing (required)");
  // A missing top-level key has no line to point at.
  EXPECT_EQ(error_of([&] { file.top_level().required<std::string>("mesh"); }), f + ": mesh: missing (required)");
  EXPECT_EQ(error_of([&] { file.section("human").vector3("position"); }),
            f + ": human.position: missing (required)");
}

TEST_F(ConfigFileTest, BadValues) {
  const std::string f = write("grid:\n  resolution: 0\n  min: [0, 0]\n  max: [0, 1, .nan]\n  k: wide\n");
  const ConfigSection g = ConfigFile(f).section("grid");
  EXPECT_EQ(error_of([&] { g.positive("resolution", 0.3); }),
            f + ":2: grid.resolution: must be a positive number, got 0");
  EXPECT_EQ(error_of([&] { g.vector3("min"); }), f + ":3: grid.min: expected a list of 3 values, got 2");
  EXPECT_EQ(error_of([&] { g.vector3("k"); }), f + ":5: grid.k: expected a list of 3 numbers, got 'wide'");
  EXPECT_EQ(error_of([&] { g.vector3("max"); }), f + ":4: grid.max: must be a finite number, got nan");
  EXPECT_EQ(error_of([&] { g.one_of("k", "narrow", {"narrow", "normal", "tele"}); }),
            f + ":5: grid.k: expected narrow, normal or tele, got 'wide'");
  EXPECT_EQ(error_of([&] { g.choice("k", 0, {{"narrow", 1}, {"normal", 2}}); }),
            f + ":5: grid.k: expected narrow or normal, got 'wide'");
  EXPECT_EQ(error_of([&] { g.fail("k", "too wide"); }), f + ":5: grid.k: too wide");
  EXPECT_EQ(error_of([&] { g.checked([] { throw std::invalid_argument("min above max"); }); }),
            f + ":1: grid: min above max");
}

TEST_F(ConfigFileTest, NotAMapAndRepeatedKeys) {
  const std::string f = write("robot: 3\nhuman:\n  a: 1\n  a: 2\n");
  ConfigFile file(f);
  EXPECT_EQ(error_of([&] { file.section("robot").check_keys({"camera"}); }),
            f + ":1: robot: expected a map of settings, got '3'");
  EXPECT_EQ(error_of([&] { file.section("robot").get("camera", 1); }),
            f + ":1: robot: expected a map of settings, got '3'");
  EXPECT_EQ(error_of([&] { file.section("human").check_keys({"a"}); }),
            f + ":4: human.a: given twice (first at line 3)");
  write("[1, 2]\n");
  EXPECT_EQ(error_of([&] { ConfigFile{f}; }), f + ":1: expected a map of settings at the top level, got a list");
}

TEST_F(ConfigFileTest, SyntaxErrorsAndMissingFiles) {
  const std::string f = write("a: 1\n  b: 2\n");
  EXPECT_EQ(error_of([&] { ConfigFile{f}; }), f + ":2: YAML syntax error: illegal map value");
  // yaml-cpp reports an unclosed bracket past the end; the message points at the last line.
  write("name: x\nmesh: [unclosed\n");
  EXPECT_EQ(error_of([&] { ConfigFile{f}; }), f + ":2: YAML syntax error: end of sequence flow not found");
  const std::string none = (dir / "none.yaml").string();
  EXPECT_EQ(error_of([&] { ConfigFile{none}; }), none + ": no such file");
}

TEST_F(ConfigFileTest, StringsHaveNoFileName) {
  const ConfigSection s = ConfigSection::from_string("x: 1\ny: abc\n", "planning");
  EXPECT_EQ(error_of([&] { s.get("y", 0.0); }), "2: planning.y: expected a number, got 'abc'");
  EXPECT_EQ(error_of([&] { s.required<int>("z"); }), "planning.z: missing (required)");
  EXPECT_EQ(error_of([] { ConfigFile::from_string("a: [1\n"); }),
            "1: YAML syntax error: end of sequence flow not found");
}

TEST_F(ConfigFileTest, ReadsValuesOverFallbacks) {
  const std::string f = write("robot:\n  max_range: 4\n  tags: [a, b]\n  empty:\n  sub: {k: 2}\n");
  ConfigFile file(f);
  const ConfigSection r = file.section("robot");
  EXPECT_NO_THROW(r.check_keys({"max_range", "tags", "empty", "sub"}));
  EXPECT_EQ(r.positive("max_range", 5.0), 4.0);
  EXPECT_EQ(r.get("min_range", 0.1), 0.1);
  EXPECT_EQ(r.get("empty", 7), 7);  // an empty value is "not given"
  EXPECT_FALSE(r.has("empty"));
  EXPECT_EQ(r.get("tags", std::vector<std::string>{}), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r.child("sub").required<int>("k"), 2);
  EXPECT_EQ(r.child("sub").path(), "robot.sub");
  EXPECT_FALSE(r.child("nothing").present());
  EXPECT_EQ(r.child("nothing").get("k", 3), 3);
  EXPECT_FALSE(file.section("absent").present());
  EXPECT_NO_THROW(file.finish());
}

// A value spanning lines (a fuzzer's find) is quoted on one line.
TEST(ConfigErrorFormat, AValueSpanningLinesStaysOneLine) {
  try {
    ConfigFile::from_string("\"tix\n\no:#\"\n");
    ADD_FAILURE() << "a scalar document was accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "1: expected a map of settings at the top level, got 'tix\\x0ao:#'");
  }
}

}  // namespace
}  // namespace coexplore
