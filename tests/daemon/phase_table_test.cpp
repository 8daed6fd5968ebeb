#include "daemon/services/phase_table.hpp"

#include <gtest/gtest.h>

using namespace orientd;

namespace {

Timestamp at(double s) { return Timestamp{} + Duration::from_seconds(1000.0 + s); }

// The simulator's phases of a slew from 60 s (20 s ramps, 40 s coast), on the run's timeline.
std::vector<sim::Phase> slew_phases() {
  return {{"before", at(0), at(60)}, {"slew", at(60), at(140)}, {"accel", at(60), at(80)},
          {"coast", at(80), at(120)}, {"decel", at(120), at(140)}, {"after", at(140), at(181)}};
}

}  // namespace

TEST(PhaseTable, RowsFollowTheSimulatedMotionAndEndWithTheRun) {
  const PhaseTable t(slew_phases(), at(0), Duration::from_s(180));
  std::vector<std::string> names;
  for (const auto& r : t.rows()) names.push_back(r.name);
  EXPECT_EQ(names, (std::vector<std::string>{"start-up", "steady pointing", "manoeuvre", "  accelerating", "  coasting",
                                             "  decelerating", "after it"}));
  EXPECT_EQ(t.rows().front().end, at(PhaseTable::kStartup_s));
  EXPECT_EQ(t.rows().back().end, at(180));  // cut at the run's end, not the simulator's margin

  // A run shorter than the start-up: one row; one that stops mid-slew keeps what it reached.
  EXPECT_EQ(PhaseTable(slew_phases(), at(0), Duration::from_s(20)).rows().size(), 1u);
  const PhaseTable mid(slew_phases(), at(0), Duration::from_s(100));
  EXPECT_EQ(mid.rows().back().name, "  coasting");
  EXPECT_EQ(mid.rows().back().end, at(100));
  // No slew (orbital pointing): start-up and the rest.
  const PhaseTable orbital({}, at(0), Duration::from_s(100));
  ASSERT_EQ(orbital.rows().size(), 2u);
  EXPECT_EQ(orbital.rows()[1].name, "after start-up");
}

TEST(PhaseTable, EachOutputCountsInEveryRowThatHoldsItsTime) {
  PhaseTable t(slew_phases(), at(0), Duration::from_s(180));
  t.add(at(10), Vec3(30, 40, 0), Vec3(3, 4, 0));   // start-up
  t.add(at(70), Vec3(3, 0, 4), Vec3(1, 1, 1));     // manoeuvre and accelerating
  t.add(at(75), Vec3(4, 0, 3), Vec3(1, 1, 1));
  t.add(at(180), Vec3(99, 99, 99), Vec3(9, 9, 9));  // at the run's end: in no row
  const auto& r = t.rows();
  EXPECT_EQ(r[0].n, 1u);
  EXPECT_EQ(r[1].n, 0u);
  EXPECT_EQ(r[2].n, 2u);
  EXPECT_EQ(r[3].n, 2u);
  EXPECT_EQ(r[4].n, 0u);
  const std::string text = t.render();
  // RMS per axis: manoeuvre X = sqrt((9 + 16) / 2) = 3.5, Z the same, Y 0.
  EXPECT_NE(text.find("#   manoeuvre           60-140         2      3.5 /   0.0 /   3.5      1.0 /   1.0 /   1.0   20\", 18 \"/s"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("#   steady pointing     30-60          0   (no output with a source)"), std::string::npos) << text;
  EXPECT_EQ(PhaseTable(slew_phases(), at(0), Duration::from_s(180)).render(), "");  // nothing compared: no table
}
