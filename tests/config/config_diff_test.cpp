// The typed config diff behind SIGHUP: every changed key is found (of every kind), marked
// reloadable exactly when the registry says so, and only the reloadable ones are copied.
#include "config/diff.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace orientd;

namespace {

const ConfigChange* find(const std::vector<ConfigChange>& v, const std::string& key) {
  const auto it = std::find_if(v.begin(), v.end(), [&](const ConfigChange& c) { return c.key == key; });
  return it == v.end() ? nullptr : &*it;
}

}  // namespace

TEST(ConfigDiff, IdenticalConfigsHaveNoChanges) {
  const OrientdConfig a;
  EXPECT_TRUE(config_changes(a, a).empty());
}

TEST(ConfigDiff, TheReloadableKeysAreTheSupervisorsOnly) {
  EXPECT_EQ(reloadable_keys(), (std::vector<std::string>{"run.status_interval_s", "run.heartbeat_timeout_s", "persist.interval_s"}));
}

TEST(ConfigDiff, FindsAChangeOfEveryKindAndMarksWhatIsReloadable) {
  const OrientdConfig a;
  OrientdConfig b = a;
  b.run.status_interval = Duration::from_ms(2500);                        // duration, reloadable
  b.sim.seed = a.sim.seed + 1;                                             // integer
  b.estimator.gyro.filter.switch_k_sigma = a.estimator.gyro.filter.switch_k_sigma + 1;  // double
  b.estimator.kind = "joint";                                              // enum
  b.can.interface = "can7";                                                // interface name
  b.estimator.gyro.sensors[0].axis_ref = Vec3(0, 1, 0);                    // unit vector
  b.can.fd = !a.can.fd;                                                    // bool
  const auto changes = config_changes(a, b);
  ASSERT_EQ(changes.size(), 7u);
  const ConfigChange* status = find(changes, "run.status_interval_s");
  ASSERT_NE(status, nullptr);
  EXPECT_TRUE(status->reloadable);
  EXPECT_EQ(status->new_value, "2.5");
  for (const char* key : {"sim.seed", "gyro.filter.switch_k_sigma", "estimator.kind", "can.interface", "gyro.sensor1.axis", "can.fd"}) {
    const ConfigChange* c = find(changes, key);
    ASSERT_NE(c, nullptr) << key;
    EXPECT_FALSE(c->reloadable) << key;
    EXPECT_NE(c->old_value, c->new_value) << key;
  }
  EXPECT_EQ(find(changes, "estimator.kind")->new_value, "\"joint\"");
}

TEST(ConfigDiff, ApplyCopiesOnlyTheReloadableKeys) {
  const OrientdConfig live;
  OrientdConfig file = live;
  file.run.status_interval = Duration::from_s(7);
  file.run.heartbeat_timeout = Duration::from_ms(700);
  file.persist.interval = Duration::from_s(77);
  file.sim.seed = live.sim.seed + 5;
  file.estimator.kind = "kalman";
  OrientdConfig applied = live;
  apply_reloadable(file, applied);
  EXPECT_EQ(applied.run.status_interval, Duration::from_s(7));
  EXPECT_EQ(applied.run.heartbeat_timeout, Duration::from_ms(700));
  EXPECT_EQ(applied.persist.interval, Duration::from_s(77));
  EXPECT_EQ(applied.sim.seed, live.sim.seed);
  EXPECT_EQ(applied.estimator.kind, live.estimator.kind);
  // What is left differs from the file only in keys that are not reloadable.
  for (const ConfigChange& c : config_changes(applied, file)) EXPECT_FALSE(c.reloadable) << c.key;
}
