#include "mine.hpp"

#include "freeway/core/motion_check.hpp"

namespace mine {

freeway::Plan StraightIfFree::plan(const freeway::Scenario& s, const freeway::ParamMap& options) {
  freeway::Plan p;
  p.scenario = s.name;
  p.margin = freeway::param_number(options, "margin", 0.0);
  freeway::Pose turn_point = s.goal;
  turn_point.theta = s.start.theta;
  p.waypoints = {s.start, turn_point};
  p.motions = {freeway::Motion::translate};
  if (s.goal.theta != s.start.theta) {
    p.waypoints.push_back(s.goal);
    p.motions.push_back(freeway::Motion::rotate);
  }
  const freeway::MotionCheck check = freeway::check_motion(s, p.waypoints, p.motions);
  if (!check.collision_free || check.min_clearance < p.margin) {
    p.status = freeway::PlanStatus::no_path;
    p.message = "the straight line comes closer than the margin to \"" + check.obstacle + "\"";
    p.waypoints.clear();
    p.motions.clear();
    return p;
  }
  p.status = freeway::PlanStatus::found;
  p.length = freeway::path_length(p.waypoints);
  p.min_clearance = check.min_clearance;
  return p;
}

}  // namespace mine
