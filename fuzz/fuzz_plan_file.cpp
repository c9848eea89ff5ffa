// Plan files: any bytes as a plan (`plan_from_json`). The reader either throws InputError
// with issues or returns a plan whose schedule keeps the format's rules (one time per
// waypoint, finite, the first 0, non-decreasing, equal times only at equal poses) and that
// writes back to the same values. A timed plan of a modest size is then checked in
// space-time against a small world with a sliding door and a turning bar: no exception but
// the checker's own std::invalid_argument, clearances >= 0, a first contact within the
// plan's time span.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "freeway/core/moving_check.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace freeway;

const Scenario& moving_world() {
  static const Scenario s = scenarios::parse_scenario(
      R"({"format": "freeway/scenario@1", "name": "doors", "bounds": [0, 0, 10, 6],
          "robot": {"polygon": [[-0.2, -0.2], [0.2, -0.2], [0, 0.3]]},
          "obstacles": [
            {"name": "door", "rect": [5, 0, 0.4, 4], "motion": {"keyframes": [[4, 0, 0, 0], [6, 0, 3.5, 0]]}},
            {"name": "bar", "rect": [1, 4.4, 2, 0.2],
             "motion": {"keyframes": [[0, 0, 0, 0], [8, 0, 0, 6.283185307179586]], "repeat": "loop"}},
            {"name": "shuttle", "rect": [7, 1, 0.5, 0.5],
             "motion": {"keyframes": [[0, 0, 0, 0], [3, 0, 3, 0.5]], "repeat": "ping-pong"}}],
          "start": [1, 1], "goal": [9, 1]})",
      "fuzz-world.json", "");
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Plan plan;
  try {
    plan = scenarios::plan_from_json(scenarios::parse_json(text, "fuzz.json"), "fuzz.json");
  } catch (const scenarios::InputError& e) {
    if (e.issues().empty()) fuzz::fail("InputError without issues");
    return 0;
  }
  if (!plan.timed()) return 0;
  const auto& t = plan.times;
  if (t.size() != plan.waypoints.size()) fuzz::fail("times and waypoints differ in number");
  if (t.front() != 0.0) fuzz::fail("a schedule starting at " + fuzz::num(t.front()));
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || t[i] < t[i - 1])
      fuzz::fail("times not finite and non-decreasing at " + std::to_string(i));
    const Pose& a = plan.waypoints[i - 1];
    const Pose& b = plan.waypoints[i];
    if (t[i] == t[i - 1] && (a.x != b.x || a.y != b.y || a.theta != b.theta))
      fuzz::fail("a move in no time accepted at " + std::to_string(i));
  }
  const Plan back = scenarios::plan_from_json(scenarios::plan_to_json(plan), "back.json");
  if (back.times != plan.times || back.waypoints.size() != plan.waypoints.size())
    fuzz::fail("a timed plan does not read back as written");

  // The space-time check on plans small enough to check quickly.
  if (t.size() > 32 || t.back() > 100) return 0;
  for (const Pose& p : plan.waypoints)
    if (!(std::fabs(p.x) < 1e3 && std::fabs(p.y) < 1e3 && std::fabs(p.theta) < 1e3)) return 0;
  try {
    const TimedMotionCheck c = check_timed_motion(moving_world(), plan.waypoints, plan.times);
    for (const ClosestApproach& a : c.closest)
      if (!(a.distance >= 0.0)) fuzz::fail("a negative clearance to " + a.obstacle + ": " + fuzz::num(a.distance));
    if (c.first_contact && !(c.first_contact->time >= t.front() - 1e-9 && c.first_contact->time <= t.back() + 1e-9))
      fuzz::fail("a contact outside the plan's time span: " + fuzz::num(c.first_contact->time));
    if (c.collision_free != !c.first_contact.has_value()) fuzz::fail("collision_free disagrees with the contacts");
    (void)check_schedule(plan.waypoints, plan.times, MotionLimits{});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
