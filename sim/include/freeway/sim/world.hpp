#pragma once
/// The Box2D world of a scenario. Box2D types stay inside sim/: this header shows only
/// core value types.

#include <memory>
#include <string>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::sim {

/// Box2D's collision skin around every polygon, metres (b2_polygonRadius).
double polygon_skin();
/// Box2D's largest polygon vertex count (b2_maxPolygonVertices).
std::size_t max_polygon_vertices();

/// Why Box2D would reject this convex piece (its b2PolygonShape::Set asserts on it in
/// Debian's build), or "" when it is accepted: too many vertices, vertices that Box2D
/// welds together (closer than half its linear slop, 0.0025 m), a hull with fewer than
/// three points, or an area below its epsilon. The check reproduces Box2D's own welding
/// and hull steps in single precision, so a piece that passes never aborts the process.
std::string piece_problem(const Polygon& piece);

/// A zero-gravity Box2D world built from a scenario: every convex piece of an obstacle that
/// does not move as its own static body (placed at the piece's vertex mean, so float
/// coordinates stay accurate far from the origin), every moving obstacle as one kinematic
/// body of its pieces at its file pose with the body's origin at the motion's pivot
/// (execute() drives it along its keyframes), four static walls just outside the bounds ("wall-south",
/// "wall-north", "wall-west", "wall-east"), and the robot as a dynamic bullet body made
/// of its convex pieces at the start pose (a point robot is a disk of radius 1e-3 m).
/// Density (kg/m^2) and friction come from the scenario's `sim` block.
/// Construction throws std::invalid_argument naming the obstacle and piece Box2D would
/// reject.
class World {
 public:
  explicit World(const Scenario& scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Static bodies: one per piece of an obstacle that does not move and one per wall.
  std::size_t static_body_count() const;
  /// Static fixtures: one per piece of an obstacle that does not move and one per wall.
  std::size_t static_fixture_count() const;
  /// Robot fixtures: one per convex piece (1 for a point robot's disk).
  std::size_t robot_fixture_count() const;
  /// Names of the obstacles the robot's fixtures overlap at a pose (Box2D's exact
  /// b2TestOverlap on the core shapes, skin included); empty for a point robot.
  std::vector<std::string> overlapping_obstacles(const Pose& pose) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace freeway::sim
