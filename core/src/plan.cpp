#include "freeway/core/plan.hpp"

#include <array>
#include <cmath>

namespace freeway {
namespace {

constexpr std::array<std::pair<PlanStatus, std::string_view>, 5> kStatusNames{{
    {PlanStatus::found, "found"},
    {PlanStatus::no_path, "no_path"},
    {PlanStatus::invalid_start, "invalid_start"},
    {PlanStatus::invalid_goal, "invalid_goal"},
    {PlanStatus::timeout, "timeout"},
}};

constexpr std::array<std::pair<Motion, std::string_view>, 3> kMotionNames{{
    {Motion::translate, "translate"},
    {Motion::rotate, "rotate"},
    {Motion::translate_rotate, "translate-rotate"},
}};

}  // namespace

std::string_view to_string(PlanStatus s) {
  for (const auto& [value, name] : kStatusNames) {
    if (value == s) return name;
  }
  return "unknown";
}

std::optional<PlanStatus> parse_plan_status(std::string_view s) {
  for (const auto& [value, name] : kStatusNames) {
    if (name == s) return value;
  }
  return std::nullopt;
}

std::string_view to_string(Motion m) {
  for (const auto& [value, name] : kMotionNames) {
    if (value == m) return name;
  }
  return "unknown";
}

std::optional<Motion> parse_motion(std::string_view s) {
  for (const auto& [value, name] : kMotionNames) {
    if (name == s) return value;
  }
  return std::nullopt;
}

std::string motion_names() {
  std::string out;
  for (const auto& [value, name] : kMotionNames) {
    if (!out.empty()) out += ", ";
    out += '"';
    out += name;
    out += '"';
  }
  return out;
}

double path_length(const std::vector<Pose>& waypoints) {
  double total = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    total += distance(waypoints[i - 1].position(), waypoints[i].position());
  }
  return total;
}

double motion_cost(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions, double rotation_weight) {
  double total = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const Motion m = i - 1 < motions.size() ? motions[i - 1] : Motion::translate;
    if (m == Motion::rotate) {
      total += rotation_weight * std::abs(wrap_angle(waypoints[i].theta - waypoints[i - 1].theta));
    } else if (m == Motion::translate_rotate) {
      total += distance(waypoints[i - 1].position(), waypoints[i].position()) +
               rotation_weight * std::abs(wrap_angle(waypoints[i].theta - waypoints[i - 1].theta));
    } else {
      total += distance(waypoints[i - 1].position(), waypoints[i].position());
    }
  }
  return total;
}

}  // namespace freeway
