#pragma once
/// Euclidean distances with witness points.

#include "freeway/core/polygon.hpp"

namespace freeway {

/// A distance and the closest points that realise it (on the first and second argument).
struct DistanceResult {
  double distance = 0.0;  ///< metres; 0 when the shapes touch or overlap
  Vec2 a;                 ///< witness point on the first shape
  Vec2 b;                 ///< witness point on the second shape
};

DistanceResult point_segment_distance(Vec2 p, Vec2 a, Vec2 b);
/// Distance between closed segments [a0,a1] and [b0,b1]; 0 when they intersect.
DistanceResult segment_segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);
/// Distance between the closed regions of two convex counter-clockwise polygons;
/// 0 (with a common point as both witnesses) when they intersect or touch.
DistanceResult convex_distance(const Polygon& A, const Polygon& B);
/// Distance from a point to the closed region of a simple polygon (0 inside).
DistanceResult point_polygon_distance(Vec2 p, const Polygon& poly);
/// Distance from a point to the boundary of a polygon (positive inside and outside).
DistanceResult point_boundary_distance(Vec2 p, const Polygon& poly);

}  // namespace freeway
