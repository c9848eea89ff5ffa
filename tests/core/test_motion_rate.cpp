// ObstacleMotion::rate_at against the motion itself: on every constant-velocity piece the
// displacement moves at the rate rate_at gives, including at the pieces' first instants
// (the breakpoints, where a repeated keyframe time may come back from fmod rounded down).
#include <gtest/gtest.h>

#include <random>

#include "freeway/core/moving.hpp"

namespace freeway {
namespace {

ObstacleMotion random_motion(std::mt19937& rng, Repeat repeat) {
  std::uniform_real_distribution<double> step(0.1, 1.7), off(-2.0, 2.0);
  ObstacleMotion m;
  m.repeat = repeat;
  m.pivot = {off(rng), off(rng)};
  const int n = 2 + static_cast<int>(rng() % 4);
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    m.keyframes.push_back({t, off(rng), off(rng), off(rng)});
    t += step(rng);
  }
  if (repeat == Repeat::loop) {
    Keyframe last = m.keyframes.front();
    last.t = t;
    m.keyframes.push_back(last);
  }
  return m;
}

void expect_rate_matches_motion(const ObstacleMotion& m, double t, double next, const std::string& what) {
  // The displacement over the piece [t, next] is linear: its slope is the rate at t.
  const Displacement r = m.rate_at(t);
  const Displacement a = m.at(t), b = m.at(next);
  const double h = next - t;
  EXPECT_NEAR(r.dx, (b.dx - a.dx) / h, 1e-6) << what;
  EXPECT_NEAR(r.dy, (b.dy - a.dy) / h, 1e-6) << what;
  EXPECT_NEAR(r.dtheta, (b.dtheta - a.dtheta) / h, 1e-6) << what;
}

TEST(ObstacleMotionRate, IsTheSlopeOfEveryPieceFromItsFirstInstant) {
  std::mt19937 rng(20261221);
  int checked = 0;
  for (Repeat repeat : {Repeat::once, Repeat::loop, Repeat::ping_pong}) {
    for (int trial = 0; trial < 40; ++trial) {
      const ObstacleMotion m = random_motion(rng, repeat);
      const double horizon = 5.0 * m.duration() + 1.0;
      std::vector<double> cuts = m.breakpoints(0.0, horizon);
      cuts.insert(cuts.begin(), 0.0);
      cuts.push_back(horizon);
      for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        const std::string what = std::string(to_string(repeat)) + " trial " + std::to_string(trial) + " piece [" +
                                 std::to_string(cuts[i]) + ", " + std::to_string(cuts[i + 1]) + "]";
        expect_rate_matches_motion(m, cuts[i], cuts[i + 1], what);
        expect_rate_matches_motion(m, 0.5 * (cuts[i] + cuts[i + 1]), cuts[i + 1], what + " middle");
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace freeway
