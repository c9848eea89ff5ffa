#include "freeway/sim/reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace freeway::sim {

Trapezoid Trapezoid::make(double length, double max_rate, double max_accel) {
  Trapezoid p;
  if (!(length > 0.0)) return p;
  p.length = length;
  p.accel = max_accel;
  if (length >= max_rate * max_rate / max_accel) {
    p.peak_rate = max_rate;
    p.t_ramp = max_rate / max_accel;
    p.t_cruise = (length - max_rate * max_rate / max_accel) / max_rate;
  } else {
    p.peak_rate = std::sqrt(length * max_accel);
    p.t_ramp = p.peak_rate / max_accel;
  }
  return p;
}

double Trapezoid::position(double t) const {
  if (length <= 0.0 || t <= 0.0) return 0.0;
  const double T = duration();
  if (t >= T) return length;
  if (t < t_ramp) return 0.5 * accel * t * t;
  if (t < t_ramp + t_cruise) return 0.5 * accel * t_ramp * t_ramp + peak_rate * (t - t_ramp);
  const double r = T - t;
  return std::clamp(length - 0.5 * accel * r * r, 0.0, length);
}

double Trapezoid::rate(double t) const {
  if (length <= 0.0 || t <= 0.0) return 0.0;
  const double T = duration();
  if (t >= T) return 0.0;
  if (t < t_ramp) return accel * t;
  if (t < t_ramp + t_cruise) return peak_rate;
  return accel * (T - t);
}

double Trapezoid::time_at(double d) const {
  if (d <= 0.0 || length <= 0.0) return 0.0;
  if (d >= length) return duration();
  const double d_ramp = 0.5 * accel * t_ramp * t_ramp;
  if (d <= d_ramp) return std::sqrt(2.0 * d / accel);
  if (d <= length - d_ramp) return t_ramp + (d - d_ramp) / peak_rate;
  return duration() - std::sqrt(2.0 * (length - d) / accel);
}

Reference::Reference(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions, const MotionLimits& limits,
                     double start_theta) {
  if (waypoints.empty()) throw std::invalid_argument("the plan has no waypoints");
  if (motions.size() + 1 != waypoints.size()) {
    throw std::invalid_argument("the plan has " + std::to_string(waypoints.size()) + " waypoints but " +
                                std::to_string(motions.size()) + " motions (expected one fewer motion than waypoints)");
  }
  if (!(limits.max_speed > 0 && limits.max_accel > 0 && limits.max_turn_rate > 0 && limits.max_turn_accel > 0)) {
    throw std::invalid_argument("motion limits must be positive");
  }
  Pose cur = waypoints[0];
  cur.theta = start_theta + wrap_angle(waypoints[0].theta - start_theta);
  double t = 0.0;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    ReferenceSegment seg;
    seg.motion = motions[i];
    seg.t0 = t;
    seg.from = cur;
    const Pose& next = waypoints[i + 1];
    seg.to = {next.x, next.y, cur.theta + wrap_angle(next.theta - cur.theta)};
    const double dist = distance(seg.from.position(), seg.to.position());
    const double turn = std::abs(seg.to.theta - seg.from.theta);
    Trapezoid lin = Trapezoid::make(dist, limits.max_speed, limits.max_accel);
    Trapezoid ang = Trapezoid::make(turn, limits.max_turn_rate, limits.max_turn_accel);
    seg.turn_profile = ang.duration() > lin.duration();
    seg.profile = seg.turn_profile ? ang : lin;
    t += seg.duration();
    cur = seg.to;
    segments_.push_back(seg);
  }
  final_ = cur;
  duration_ = t;
}

Reference::Reference(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                     const std::vector<double>& times, const MotionLimits& limits, double start_theta)
    : Reference(waypoints, motions, limits, start_theta) {
  if (times.empty()) return;
  if (times.size() != waypoints.size()) {
    throw std::invalid_argument("the plan has " + std::to_string(waypoints.size()) + " waypoints but " +
                                std::to_string(times.size()) + " times (expected one time per waypoint)");
  }
  if (times[0] != 0.0) throw std::invalid_argument("the plan's first time must be 0");
  double t = 0.0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    ReferenceSegment& seg = segments_[i];
    const double span = times[i + 1] - times[i];
    if (!std::isfinite(times[i + 1]) || !(span >= 0.0)) {
      throw std::invalid_argument("the plan's times must be finite and non-decreasing (times[" + std::to_string(i + 1) +
                                  "])");
    }
    if (span == 0.0 && !seg.at_rest()) {
      throw std::invalid_argument("the plan's waypoints " + std::to_string(i) + " and " + std::to_string(i + 1) +
                                  " are different poses at the same time");
    }
    // One constant rate over the span, over the distance or, for a turn in place, the
    // turn: pose_at() then moves the pose linearly in time.
    const double dist = distance(seg.from.position(), seg.to.position());
    const double turn = std::abs(seg.to.theta - seg.from.theta);
    seg.turn_profile = !(dist > 0.0);
    seg.profile = {};
    seg.profile.length = seg.turn_profile ? turn : dist;
    seg.profile.t_cruise = span;
    if (span > 0.0) seg.profile.peak_rate = seg.profile.length / span;
    seg.t0 = t;
    t = times[i + 1];
  }
  duration_ = t;
}

double Reference::waiting_time() const {
  std::size_t last = segments_.size();
  while (last > 0 && (segments_[last - 1].at_rest() || segments_[last - 1].duration() <= 0.0)) --last;
  double w = 0.0;
  for (std::size_t i = 0; i < last; ++i)
    if (segments_[i].at_rest()) w += segments_[i].duration();
  return w;
}

Pose Reference::pose_at(double t) const {
  if (segments_.empty() || t >= duration_) return final_;
  if (t <= 0.0) return segments_.front().from;
  // Last segment starting at or before t.
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double v, const ReferenceSegment& s) { return v < s.t0; });
  const ReferenceSegment& s = *(it - 1);
  if (s.profile.length <= 0.0) return s.to;
  const double u = s.profile.position(t - s.t0) / s.profile.length;
  if (u >= 1.0) return s.to;
  return {s.from.x + (s.to.x - s.from.x) * u, s.from.y + (s.to.y - s.from.y) * u,
          s.from.theta + (s.to.theta - s.from.theta) * u};
}

}  // namespace freeway::sim
