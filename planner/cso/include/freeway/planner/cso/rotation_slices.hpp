#pragma once
/// SE(2) planning for the CSO planner (`--method cso` with rotation on): the robot
/// translates at fixed orientations and rotates in place between them.
///
/// The orientation circle is cut into K slices θ_k = θ_start + 2πk/K (k = 0..K-1), so
/// the start orientation is a slice; when the goal orientation is none of them it is
/// one more slice, between its two neighbours. Every slice has its CSO space (the
/// C-obstacles of the robot rotated to θ_k and their visibility roadmap, cso.hpp).
///
/// Slices are joined at rotation points: the start and goal positions and points of
/// large clearance, the generalised Voronoi diagram of every slice's free space (see
/// Se2Options). A rotation point p joins slice k to the next one when the robot rotating
/// in place at p over that turn keeps a clearance of at least margin + kRotationSlack.
/// The turn is split at a fixed grid of 2π/N (N = K·⌈256/K⌉, so for K a power of two up
/// to 256 every K checks the same elementary turns, and a finer K keeps every rotation a
/// coarser K had) and each elementary turn is bounded conservatively: every convex robot
/// piece by the hull of the piece at both ends and the apexes of the tangents to its
/// vertices' arcs, measured exactly against every obstacle piece and the world walls.
/// Within a slice the start and goal join the roadmap as in a translation query, and
/// every point joins, by free segments, the start, the goal, its nearest active points
/// and its nearest roadmap nodes. A point is active in a slice when it is free there and
/// can rotate to a neighbouring slice.
///
/// One search of the chosen algorithm runs over the combined graph; cost = translation
/// length + w·|Δθ| with w the rotation weight (default: the robot's radius about its
/// reference point, so a radian costs what the farthest point travels). The A*
/// heuristic is a lower bound that holds at every orientation: the shortest way to the
/// goal round the obstacles grown by the largest disk about the reference point inside
/// the robot plus the margin (a regular polygon inscribed in it), plus w times the angle
/// still to turn; nodes that bound separates from the goal are left out of the search.
/// A slice's roadmap is indexed when the search first reaches the slice, and a node's
/// edges are swept when the search first expands it (LazyVisibilityRoadmap: the same
/// edges in the same order as joining the whole slice at once). The bound's value at a
/// point comes from sweeps bounded by ellipses round the point and the goal first, its
/// candidates tested by value (the same value as testing them all).
///
/// Consecutive elementary turns of the found path are merged into one rotate motion as
/// far as check_motion (default arc tolerance) accepts it with clearance >= margin.
/// Then, when the path turns, a shortcut pass (se2_shortcut.hpp) replaces stretches of
/// it by translate_rotate motions (straight while turning) where that is cheaper and
/// check_motion finds them clear by margin + kRotationSlack; a plan that does not turn
/// is left as it is.
///
/// In a large world the search is confined to a window: the square tiles (of the robot's
/// radius) within window_reach robot radii (plus the margin) of a guide path, which is the
/// translation at the start orientation (from a roadmap swept only where its A* goes, for
/// A* and Dijkstra) or, without one, the shortest way round the obstacles grown by the
/// disk inside the robot. The window is a world of its own: the
/// bounding box of its tiles, the obstacles that come near them, and walls over the other
/// tiles of that box. Its rotation points come from the Voronoi diagram of that world's
/// obstacles (one diagram for every orientation), so a slice's C-obstacles are built only
/// when the search reaches it. Its plans are valid in the whole world (their clearance is
/// measured there); a window that finds none is widened four times, then the whole world is
/// searched. Where the window would cover every tile, the whole world is searched at once,
/// so small worlds plan exactly as without it.
///
/// A point robot does not depend on its orientation: it translates at the start
/// orientation and turns at the goal. Lengths are metres, angles radians.

#include <cstddef>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cspace/clearance.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner {

/// m: what a rotation edge keeps beyond the margin, so that no planned rotation merely
/// touches an obstacle (with margin 0) and check_motion, which bounds an elementary turn
/// by the same hulls, finds at least the margin on it.
inline constexpr double kRotationSlack = 1e-3;

/// Options of one SE(2) planning request.
struct Se2Options {
  double margin = 0.0;            ///< m, >= 0
  std::size_t theta_slices = 32;  ///< K >= 1
  /// m per radian; negative means the robot's radius about its reference point.
  double rotation_weight = -1.0;
  SearchAlgorithm search = SearchAlgorithm::astar;
  std::size_t alternatives = 0;  ///< see plan_se2
  bool geometry = false;         ///< start slice's C-obstacles and roadmap in the plan
  /// Where the rotation points come from (besides the start and goal). By default the
  /// generalised Voronoi diagram of every slice's free space (C-space), sampled at the
  /// local clearance clamped to [sample_min, sample_max] robot radii: points as far from
  /// the C-obstacles as the slice allows, dense where the free space is narrow.
  bool cspace_gvd = true;
  double sample_min = 1.0 / 16.0;
  double sample_max = 1.0;
  /// Rotation points are rounded to a lattice of `snap` robot radii (0: not rounded), or
  /// where the robot turns freely to the coarsest lattice of up to `snap_max` radii
  /// (`snap` times a power of two) that keeps it turning freely.
  double snap = 1.0 / 64.0;
  double snap_max = 2.0;
  /// Each rotation point is joined by a straight segment, where free, to this many of
  /// the nearest rotation points of its slice.
  std::size_t neighbours = 8;
  /// ... and to this many of the nearest roadmap nodes of its slice.
  std::size_t node_neighbours = 4;
  /// Confine the search to a window (see plan_se2); false: always the whole world.
  bool window = true;
  /// The window's reach about its guide, in robot radii (plus the margin).
  double window_reach = 4.0;
  /// Shorten a turning plan with translate_rotate motions (see plan_se2); false: the
  /// slice path as found (translations and rotations in place only).
  bool shortcut = true;
};

/// Plans in SE(2) as described above. Status invalid_start / invalid_goal when the
/// robot at the start (goal) pose overlaps an obstacle or its margin, no_path when no
/// sequence of slice translations and checked rotations joins them. Waypoints carry the
/// heading; motions are translate (fixed heading), rotate (fixed position, by the
/// shortest signed angle between the waypoints' headings, always below π) or, after the
/// shortcut pass, translate_rotate (both at once); collinear
/// translations and same-direction rotations are merged. length = translation + w·
/// rotation. min_clearance is a lower bound of the clearance along the motion (exact on
/// translations, check_motion's arc bound on rotations). alternatives: further routes at
/// the start orientation, reported only when the plan is a single-slice translation.
/// stats.nodes / edges: combined graph nodes and the edges built; preprocess_ms: slices
/// and rotation points built for this request (0 when all came from the cache).
Plan plan_se2(const Scenario& scenario, const Se2Options& options);

/// Lower bound (m) of the distance between the obstacles (and the outside of the world
/// bounds) and the region swept by the robot rotating in place at `p` from heading
/// `theta0` by `turn` radians (|turn| < π), from the arc-bounding hulls described above
/// on sub-turns of at most `max_step` radians. +infinity when there is nothing to
/// measure against.
double rotation_clearance(const Scenario& scenario, Vec2 p, double theta0, double turn, double max_step = 0.0245);

}  // namespace freeway::planner
