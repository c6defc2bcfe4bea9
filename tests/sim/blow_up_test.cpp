// The blow-up checks of Simulation::step. Catches: a non-finite membrane force
// that reaches the fluid (NaN everywhere a step later) instead of an error
// naming capsule, vertex, step and time; a capsule whose volume runs away
// without the run stopping; a volume check that cannot be switched off or that
// fires on a healthy run (which must reach t_end with finite forces and its
// volume kept).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/sim/simulation.hpp"

using namespace capsflow;

namespace {

config::Config tiny(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> o{"domain.size=[8.0, 8.0, 8.0]", "grid.cells=[16, 16, 16]", "capsule[0].level=2", "time.t_end=0.5"};
  o.insert(o.end(), extra.begin(), extra.end());
  return config::build(config::builtin_default(o));
}

// The state of `s` with capsule 0's control points changed by `change`, put back into `s`.
template <class Change>
void tamper(sim::Simulation& s, Change change) {
  io::Checkpoint c = s.save_state("test");
  for (auto& [name, values] : c.arrays)
    if (name == "capsule_0_x") change(values);
  s.restore_state(c);
}

std::string error_of(sim::Simulation& s) {
  try {
    s.step();
  } catch (const NumericalError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(BlowUp, NonFiniteForceNamesCapsuleVertexStepAndTime) {
  sim::Simulation s(tiny(), 1);
  s.step();
  s.step();
  tamper(s, [](std::vector<double>& x) { x[3 * 7] = std::numeric_limits<double>::quiet_NaN(); });  // vertex 7
  const std::string e = error_of(s);
  EXPECT_NE(e.find("non-finite membrane force"), std::string::npos) << e;
  EXPECT_NE(e.find("at step 3 (t = "), std::string::npos) << e;
  EXPECT_NE(e.find("capsule 0 vertex "), std::string::npos) << e;
}

TEST(BlowUp, VolumeChangeAboveTheLimitStopsTheRun) {
  sim::Simulation s(tiny(), 1);
  tamper(s, [](std::vector<double>& x) {
    for (auto& v : x) v *= 1.02;  // volume +6.1 %
  });
  const std::string e = error_of(s);
  EXPECT_NE(e.find("capsule 0 changed its volume by 6.1"), std::string::npos) << e;
  EXPECT_NE(e.find("time.max_volume_change = 5 %"), std::string::npos) << e;

  sim::Simulation within(tiny(), 1);  // +3 %: allowed
  tamper(within, [](std::vector<double>& x) {
    for (auto& v : x) v *= 1.01;
  });
  EXPECT_NO_THROW(within.step());

  sim::Simulation off(tiny({"time.max_volume_change=0"}), 1);
  tamper(off, [](std::vector<double>& x) {
    for (auto& v : x) v *= 1.02;
  });
  EXPECT_NO_THROW(off.step());
}

TEST(BlowUp, HealthyRunPassesTheChecks) {
  // The run reaches t_end with finite forces and a volume change far below the 5 % limit, so
  // neither check had cause to fire.
  sim::Simulation s(tiny(), 1);
  EXPECT_NO_THROW(while (s.steps() < s.total_steps()) s.step());
  EXPECT_EQ(s.steps(), s.total_steps());
  EXPECT_NEAR(s.time(), 0.5, 1e-12);
  const double change = s.capsule_rows()[0].shape.volume / s.initial_volumes()[0] - 1;
  std::printf("healthy run: %ld steps, volume change %.2e, D = %.4f\n", s.steps(), change, s.capsule_rows()[0].shape.D);
  EXPECT_LT(std::abs(change), 5e-3);
  EXPECT_GT(s.capsule_rows()[0].shape.D, 0.1);  // it was sheared (0.198 measured), not left standing
  for (const Vec3& f : s.capsules()[0].F) EXPECT_TRUE(std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z));
}
