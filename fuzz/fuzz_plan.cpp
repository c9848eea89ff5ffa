// Planning on small generated worlds: the bytes choose the bounds, a robot, up to six
// obstacles (rectangles and polygons on a half-unit lattice, so shared edges, touching
// corners and collinear vertices are common), start, goal, planner (cso, ep or grid) and
// its options. A planner may answer with any status, but never crash or throw, and a
// `found` plan must run from start to goal without entering an obstacle: the exact
// checker says collision-free, or the overlap is a rounding graze of at most 1e-9 m.

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/planner.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace freeway;

constexpr double kGraze = 1e-9;  // m: overlap accepted as rounding of a touching plan

double lattice(FuzzedDataProvider& in, double lo, double hi, double unit) {
  const int n = static_cast<int>(std::floor((hi - lo) / unit));
  return lo + unit * in.ConsumeIntegralInRange(0, std::max(0, n));
}

Polygon lattice_polygon(FuzzedDataProvider& in, const Box& box, double unit, std::size_t max_vertices) {
  Polygon p;
  const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(3, max_vertices);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = lattice(in, box.min.x, box.max.x, unit);
    const double y = lattice(in, box.min.y, box.max.y, unit);
    p.vertices.push_back({x, y});
  }
  return p;
}

Robot make_robot(FuzzedDataProvider& in, double scale) {
  Robot r;
  const double s = scale * 0.125 * in.ConsumeIntegralInRange(1, 8);  // 0.125 .. 1
  switch (in.ConsumeIntegralInRange(0, 4)) {
    case 0:
      break;  // a point
    case 1:
      r.polygon = rectangle(-s / 2, -s / 2, s, s);
      break;
    case 2:
      r.polygon = Polygon{{{-s / 2, -s / 3}, {s / 2, -s / 3}, {0, s / 2}}};
      break;
    case 3:
      r.polygon = Polygon{{{0, 0}, {s, 0}, {s, s / 4}, {s / 4, s / 4}, {s / 4, s}, {0, s}}};
      break;
    default:
      r.polygon = lattice_polygon(in, Box{{-s, -s}, {s, s}}, s / 4, 6);
      break;
  }
  if (!r.polygon.vertices.empty() && !polygon_problem(r.polygon).empty()) r.polygon = {};
  return r;
}

Pose make_pose(FuzzedDataProvider& in, const Box& b, double unit) {
  static const double kHeadings[] = {0.0, 1.5707963267948966, 3.141592653589793, 0.3, -2.0};
  const double x = lattice(in, b.min.x, b.max.x, unit);
  const double y = lattice(in, b.min.y, b.max.y, unit);
  return {x, y, kHeadings[in.ConsumeIntegralInRange(0, 4)]};
}

std::string describe(const Scenario& s, const std::string& method, const ParamMap& options) {
  std::ostringstream os;
  os.precision(17);
  os << method << " on bounds [" << s.bounds.min.x << ", " << s.bounds.min.y << ", " << s.bounds.max.x << ", "
     << s.bounds.max.y << "], start (" << s.start.x << ", " << s.start.y << ", " << s.start.theta << "), goal ("
     << s.goal.x << ", " << s.goal.y << ", " << s.goal.theta << "), robot " << s.robot.polygon.size() << " vertices, "
     << s.obstacles.size() << " obstacles; options";
  for (const auto& [k, v] : options) {
    os << " " << k << "=";
    if (const double* d = std::get_if<double>(&v))
      os << *d;
    else if (const bool* b = std::get_if<bool>(&v))
      os << (*b ? "true" : "false");
    else
      os << std::get<std::string>(v);
  }
  return os.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  static const double kScales[] = {1.0, 0.1, 1.0 / 1024, 1024.0};
  const double scale = kScales[in.ConsumeIntegralInRange(0, 3)];
  const double unit = scale / 2;

  Scenario s;
  s.name = "fuzz";
  const double w = scale * in.ConsumeIntegralInRange(2, 16), h = scale * in.ConsumeIntegralInRange(2, 16);
  s.bounds = Box{{0, 0}, {w, h}};
  s.robot = make_robot(in, scale);
  const Box near{{-unit * 2, -unit * 2}, {w + unit * 2, h + unit * 2}};
  const std::size_t obstacles = in.ConsumeIntegralInRange<std::size_t>(0, 6);
  for (std::size_t i = 0; i < obstacles; ++i) {
    Polygon p;
    if (in.ConsumeBool()) {
      const double x = lattice(in, near.min.x, near.max.x, unit), y = lattice(in, near.min.y, near.max.y, unit);
      p = rectangle(x, y, unit * in.ConsumeIntegralInRange(1, 8), unit * in.ConsumeIntegralInRange(1, 8));
    } else {
      p = lattice_polygon(in, near, unit, 6);
    }
    if (!polygon_problem(p).empty()) continue;
    s.obstacles.push_back({"o" + std::to_string(i), p, {}});
  }
  s.start = make_pose(in, s.bounds, unit);
  s.goal = in.ConsumeBool() ? s.start : make_pose(in, s.bounds, unit);
  finalize(s);

  static const char* const kMethods[] = {"cso", "ep", "grid"};
  static const char* const kSearches[] = {"astar", "dijkstra", "bfs", "best-first"};
  static const char* const kObjectives[] = {"shortest", "max-clearance", "weighted"};
  static const double kMargins[] = {0.0, 0.05, 0.25};
  const std::string method = kMethods[in.ConsumeIntegralInRange(0, 2)];
  ParamMap overrides;
  overrides["margin"] = scale * kMargins[in.ConsumeIntegralInRange(0, 2)];
  overrides["search"] = std::string(kSearches[in.ConsumeIntegralInRange(0, 3)]);
  if (method == "cso") overrides["alternatives"] = static_cast<double>(in.ConsumeIntegralInRange(0, 2));
  if (method == "ep") {
    overrides["objective"] = std::string(kObjectives[in.ConsumeIntegralInRange(0, 2)]);
    overrides["mode"] = std::string(in.ConsumeBool() ? "fixed" : "rotate-anywhere");
  }
  if (method == "grid") overrides["resolution"] = std::max(w, h) / in.ConsumeIntegralInRange(8, 64);

  const planner::PlannerInfo* info = planner::find_planner(method);
  if (info == nullptr) fuzz::fail("planner " + method + " is not registered");
  const ParamMap options = planner::resolve_options(*info, s.planner, overrides);
  Plan plan;
  try {
    plan = info->make()->plan(s, options);
  } catch (const std::exception& e) {
    fuzz::fail("planner threw \"" + std::string(e.what()) + "\": " + describe(s, method, options));
  }
  if (!plan.found()) return 0;

  const std::string where = describe(s, method, options);
  if (plan.waypoints.empty()) fuzz::fail("found plan without waypoints: " + where);
  std::vector<Motion> motions = plan.motions;
  if (motions.empty()) motions.assign(plan.waypoints.size() - 1, Motion::translate);
  if (motions.size() + 1 != plan.waypoints.size()) fuzz::fail("motions do not match waypoints: " + where);
  const double tol = 1e-9 * scale;
  if (distance(plan.waypoints.front().position(), s.start.position()) > tol)
    fuzz::fail("plan does not begin at the start: " + where);
  if (distance(plan.waypoints.back().position(), s.goal.position()) > tol)
    fuzz::fail("plan does not end at the goal: " + where);
  MotionCheck c = check_motion(s, plan.waypoints, motions);
  // A rotation's swept region is bounded conservatively (by at most the arc tolerance):
  // look closer before calling an overlap on a turn a collision.
  if (!c.collision_free && c.penetration > kGraze) c = check_motion(s, plan.waypoints, motions, 1e-9 * scale);
  if (!c.collision_free && c.penetration > kGraze) {
    std::ostringstream os;
    os.precision(17);
    os << "found plan enters obstacle " << c.collision_obstacle << " by " << c.penetration << " m on motion "
       << c.collision_segment.value_or(0) << " of " << motions.size() << ": " << where << "; waypoints";
    for (const Pose& p : plan.waypoints) os << " (" << p.x << ", " << p.y << ", " << p.theta << ")";
    fuzz::fail(os.str());
  }
  return 0;
}
