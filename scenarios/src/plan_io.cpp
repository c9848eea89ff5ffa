// Plan JSON (format "freeway/plan@1"): writing, and strict reading back.

#include "freeway/scenarios/plan_io.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "freeway/scenarios/load.hpp"
#include "json_issues.hpp"

namespace freeway::scenarios {

using json = nlohmann::json;
using detail::child;
using detail::describe;
using detail::in_quotes;

namespace {

constexpr std::string_view kPlanFormat = "freeway/plan@1";

json pose_json(const Pose& p) {
  return json::array({p.x, p.y, p.theta});
}

json poses_json(const std::vector<Pose>& poses) {
  json out = json::array();
  for (const auto& p : poses) out.push_back(pose_json(p));
  return out;
}

json point_json(const Vec2& v) {
  return json::array({v.x, v.y});
}

}  // namespace

json plan_to_json(const Plan& plan) {
  json j;
  j["format"] = kPlanFormat;
  j["scenario"] = plan.scenario;
  j["method"] = plan.method;
  j["search"] = plan.search;
  j["status"] = std::string(to_string(plan.status));
  if (!plan.message.empty()) j["message"] = plan.message;
  j["length"] = plan.length;
  j["waypoints"] = poses_json(plan.waypoints);
  json motions = json::array();
  for (Motion m : plan.motions) motions.push_back(std::string(to_string(m)));
  j["motions"] = std::move(motions);
  if (plan.timed()) j["times"] = plan.times;
  j["margin"] = plan.margin;
  j["min_clearance"] = plan.min_clearance ? json(*plan.min_clearance) : json(nullptr);
  j["stats"] = {{"preprocess_ms", plan.stats.preprocess_ms},
                {"query_ms", plan.stats.query_ms},
                {"nodes", plan.stats.nodes},
                {"edges", plan.stats.edges},
                {"expanded", plan.stats.expanded}};
  json alternatives = json::array();
  for (const auto& route : plan.alternatives) alternatives.push_back(poses_json(route));
  j["alternatives"] = std::move(alternatives);
  if (plan.geometry) {
    json cso = json::array();
    for (const auto& poly : plan.geometry->cso) {
      json outline = json::array();
      for (const auto& v : poly.vertices) outline.push_back(point_json(v));
      cso.push_back(std::move(outline));
    }
    json roadmap = json::array();
    for (const auto& [a, b] : plan.geometry->roadmap) {
      roadmap.push_back(json::array({point_json(a), point_json(b)}));
    }
    json geometry = {{"cso", std::move(cso)}, {"roadmap", std::move(roadmap)}};
    if (!plan.geometry->ep_graph.empty()) {
      json ep = json::array();
      for (const auto& edge : plan.geometry->ep_graph) {
        json points = json::array();
        for (const auto& v : edge.points) points.push_back(point_json(v));
        ep.push_back({{"points", std::move(points)}, {"type", edge.type}, {"min_clearance", edge.min_clearance}});
      }
      geometry["ep_graph"] = std::move(ep);
    }
    j["geometry"] = std::move(geometry);
  }
  if (!plan.clearance_profile.empty()) {
    json profile = json::array();
    for (const auto& [s, r] : plan.clearance_profile) profile.push_back(json::array({s, r}));
    j["clearance_profile"] = std::move(profile);
  }
  if (plan.chain_code) j["chain_code"] = *plan.chain_code;
  if (plan.cells) j["cells"] = *plan.cells;
  return j;
}

namespace {

/// Checks values against the plan format, collecting every problem.
class PlanReader : public detail::JsonIssues {
 public:
  using JsonIssues::JsonIssues;

  std::optional<double> non_negative(const json& j, const std::string& p) {
    auto v = number(j, p);
    if (v && *v < 0) {
      add(p, "must be >= 0, got " + j.dump());
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::size_t> count(const json& j, const std::string& p) {
    auto v = non_negative(j, p);
    if (!v) return std::nullopt;
    if (std::floor(*v) != *v || *v > 9.007199254740992e15) {
      add(p, "expected a non-negative integer, got " + j.dump());
      return std::nullopt;
    }
    return static_cast<std::size_t>(*v);
  }

  std::optional<Vec2> point(const json& j, const std::string& p) {
    if (!j.is_array() || j.size() != 2) {
      add(p, "expected a point [x, y], got " + describe(j));
      return std::nullopt;
    }
    auto x = number(j[0], child(p, 0));
    auto y = number(j[1], child(p, 1));
    if (!x || !y) return std::nullopt;
    return Vec2{*x, *y};
  }

  std::optional<Pose> pose(const json& j, const std::string& p) {
    if (!j.is_array() || (j.size() != 2 && j.size() != 3)) {
      add(p, "expected a pose [x, y] or [x, y, theta], got " + describe(j));
      return std::nullopt;
    }
    auto x = number(j[0], child(p, 0));
    auto y = number(j[1], child(p, 1));
    std::optional<double> theta = 0.0;
    if (j.size() == 3) theta = number(j[2], child(p, 2));
    if (!x || !y || !theta) return std::nullopt;
    return Pose{*x, *y, *theta};
  }

  std::vector<Pose> poses(const json& j, const std::string& p) {
    std::vector<Pose> out;
    if (!j.is_array()) {
      add(p, "expected an array of poses [x, y, theta], got " + describe(j));
      return out;
    }
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (auto v = pose(j[i], child(p, i))) out.push_back(*v);
    }
    return out;
  }

  void read_ep_graph(const json& j, const std::string& p, std::vector<EpEdge>& out) {
    if (!j.is_array()) {
      add(p, "expected an array of edges, got " + describe(j));
      return;
    }
    for (std::size_t i = 0; i < j.size(); ++i) {
      const json& e = j[i];
      const std::string ep = child(p, i);
      if (!object(e, ep)) continue;
      keys(e, ep, {"points", "type", "min_clearance"});
      EpEdge edge;
      if (const json* pts = required(e, ep, "points")) {
        if (!pts->is_array()) {
          add(child(ep, "points"), "expected an array of [x, y] points, got " + describe(*pts));
        } else {
          for (std::size_t k = 0; k < pts->size(); ++k) {
            if (auto pt = point((*pts)[k], child(child(ep, "points"), k))) edge.points.push_back(*pt);
          }
        }
      }
      if (const json* t = required(e, ep, "type")) {
        if (auto s = string(*t, child(ep, "type"))) {
          if (*s != "edge-edge" && *s != "vertex-vertex" && *s != "vertex-edge") {
            add(child(ep, "type"), "invalid value " + in_quotes(*s) +
                                       "; expected one of \"edge-edge\", \"vertex-vertex\", \"vertex-edge\"");
          }
          edge.type = *s;
        }
      }
      if (const json* c = optional(e, "min_clearance")) {
        edge.min_clearance = number(*c, child(ep, "min_clearance")).value_or(0.0);
      }
      out.push_back(std::move(edge));
    }
  }

  /// The schedule of a timed plan: one finite time >= 0 per waypoint, the first 0,
  /// non-decreasing, equal consecutive times only at equal poses.
  void read_times(const json& v, Plan& plan, bool waypoints_ok) {
    const std::string p = "/times";
    if (!v.is_array()) {
      add(p, "expected an array of times (s, one per waypoint), got " + describe(v));
      return;
    }
    const std::size_t before = JsonIssues::count();
    std::vector<double> times;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string tp = child(p, i);
      auto t = non_negative(v[i], tp);
      if (!t) continue;
      if (i == 0 && *t != 0.0) add(tp, "a timed plan starts at time 0, got " + v[i].dump());
      if (!times.empty() && times.size() == i && *t < times.back()) {
        add(tp, "times must not decrease: " + v[i].dump() + " follows " + json(times.back()).dump());
      }
      times.push_back(*t);
    }
    if (JsonIssues::count() != before) return;
    if (waypoints_ok && times.size() != plan.waypoints.size()) {
      add(p, "expected " + std::to_string(plan.waypoints.size()) + " times (one per waypoint), got " +
                 std::to_string(times.size()));
      return;
    }
    if (!waypoints_ok) return;
    for (std::size_t i = 1; i < times.size(); ++i) {
      const Pose& a = plan.waypoints[i - 1];
      const Pose& b = plan.waypoints[i];
      if (times[i] == times[i - 1] && (a.x != b.x || a.y != b.y || a.theta != b.theta)) {
        add(child(p, i), "the robot cannot move in no time: waypoints " + std::to_string(i - 1) + " and " +
                             std::to_string(i) + " differ but both have time " + json(times[i]).dump());
      }
    }
    if (JsonIssues::count() == before) plan.times = std::move(times);
  }

  Plan read(const json& j) {
    Plan plan;
    const std::string root;
    if (!object(j, root)) return plan;
    keys(j, root,
         {"format", "scenario", "method", "search", "status", "message", "length", "waypoints", "motions", "times",
          "margin", "min_clearance", "stats", "alternatives", "geometry", "clearance_profile", "chain_code", "cells"});

    if (const json* f = required(j, root, "format")) {
      if (auto v = string(*f, "/format"); v && *v != kPlanFormat) {
        add("/format", "unsupported format " + in_quotes(*v) + "; expected " + in_quotes(kPlanFormat));
      }
    }
    if (const json* v = optional(j, "scenario")) plan.scenario = string(*v, "/scenario").value_or("");
    if (const json* v = optional(j, "method")) plan.method = string(*v, "/method").value_or("");
    if (const json* v = optional(j, "search")) plan.search = string(*v, "/search").value_or("");
    if (const json* v = optional(j, "message")) plan.message = string(*v, "/message").value_or("");

    if (const json* v = required(j, root, "status")) {
      if (auto s = string(*v, "/status")) {
        if (auto st = parse_plan_status(*s)) {
          plan.status = *st;
        } else {
          std::vector<std::string> names;
          for (PlanStatus k : {PlanStatus::found, PlanStatus::no_path, PlanStatus::invalid_start,
                               PlanStatus::invalid_goal, PlanStatus::timeout}) {
            names.emplace_back(to_string(k));
          }
          std::string message = "invalid value " + in_quotes(*s) + "; expected one of ";
          for (std::size_t i = 0; i < names.size(); ++i) message += (i ? ", " : "") + in_quotes(names[i]);
          const std::string near = nearest_name(*s, names);
          if (!near.empty()) message += "; did you mean " + in_quotes(near) + "?";
          add("/status", std::move(message));
        }
      }
    }

    if (const json* v = optional(j, "length")) plan.length = non_negative(*v, "/length").value_or(0.0);
    if (const json* v = optional(j, "margin")) plan.margin = non_negative(*v, "/margin").value_or(0.0);
    if (const json* v = optional(j, "min_clearance"); v != nullptr && !v->is_null()) {
      plan.min_clearance = number(*v, "/min_clearance");
    }

    bool waypoints_ok = true;
    if (const json* v = optional(j, "waypoints")) {
      const std::size_t before = JsonIssues::count();
      plan.waypoints = poses(*v, "/waypoints");
      waypoints_ok = JsonIssues::count() == before;
    }
    if (waypoints_ok && plan.found() && plan.waypoints.empty()) {
      add(optional(j, "waypoints") ? "/waypoints" : root, "a found plan needs at least one waypoint");
    }
    const std::size_t segments = plan.waypoints.empty() ? 0 : plan.waypoints.size() - 1;
    if (const json* v = optional(j, "motions")) {
      if (!v->is_array()) {
        add("/motions", "expected an array of motions (" + motion_names() + "), got " + describe(*v));
      } else {
        for (std::size_t i = 0; i < v->size(); ++i) {
          const std::string p = child("/motions", i);
          if (auto s = string((*v)[i], p)) {
            if (auto m = parse_motion(*s)) {
              plan.motions.push_back(*m);
            } else {
              add(p, "invalid value " + in_quotes(*s) + "; expected one of " + motion_names());
            }
          }
        }
        if (waypoints_ok && v->size() != segments) {
          add("/motions", "expected " + std::to_string(segments) + " motions (one per step between the " +
                              std::to_string(plan.waypoints.size()) + " waypoints), got " + std::to_string(v->size()));
        }
      }
    } else {
      plan.motions.assign(segments, Motion::translate);
    }

    if (const json* v = optional(j, "times")) read_times(*v, plan, waypoints_ok);

    if (const json* v = optional(j, "stats"); v != nullptr && object(*v, "/stats")) {
      keys(*v, "/stats", {"preprocess_ms", "query_ms", "nodes", "edges", "expanded"});
      if (const json* x = optional(*v, "preprocess_ms")) {
        plan.stats.preprocess_ms = non_negative(*x, "/stats/preprocess_ms").value_or(0.0);
      }
      if (const json* x = optional(*v, "query_ms")) {
        plan.stats.query_ms = non_negative(*x, "/stats/query_ms").value_or(0.0);
      }
      if (const json* x = optional(*v, "nodes")) plan.stats.nodes = count(*x, "/stats/nodes").value_or(0);
      if (const json* x = optional(*v, "edges")) plan.stats.edges = count(*x, "/stats/edges").value_or(0);
      if (const json* x = optional(*v, "expanded")) {
        plan.stats.expanded = count(*x, "/stats/expanded").value_or(0);
      }
    }

    if (const json* v = optional(j, "alternatives")) {
      if (!v->is_array()) {
        add("/alternatives", "expected an array of routes, got " + describe(*v));
      } else {
        for (std::size_t i = 0; i < v->size(); ++i) {
          plan.alternatives.push_back(poses((*v)[i], child("/alternatives", i)));
        }
      }
    }

    if (const json* g = optional(j, "geometry"); g != nullptr && object(*g, "/geometry")) {
      keys(*g, "/geometry", {"cso", "roadmap", "ep_graph"});
      PlanGeometry geometry;
      if (const json* cso = optional(*g, "cso")) {
        if (!cso->is_array()) {
          add("/geometry/cso", "expected an array of polygons, got " + describe(*cso));
        } else {
          for (std::size_t i = 0; i < cso->size(); ++i) {
            const json& outline = (*cso)[i];
            const std::string p = child("/geometry/cso", i);
            if (!outline.is_array()) {
              add(p, "expected a polygon (an array of [x, y] points), got " + describe(outline));
              continue;
            }
            Polygon poly;
            for (std::size_t k = 0; k < outline.size(); ++k) {
              if (auto pt = point(outline[k], child(p, k))) poly.vertices.push_back(*pt);
            }
            geometry.cso.push_back(std::move(poly));
          }
        }
      }
      if (const json* rm = optional(*g, "roadmap")) {
        if (!rm->is_array()) {
          add("/geometry/roadmap", "expected an array of edges [[x1, y1], [x2, y2]], got " + describe(*rm));
        } else {
          for (std::size_t i = 0; i < rm->size(); ++i) {
            const json& e = (*rm)[i];
            const std::string p = child("/geometry/roadmap", i);
            if (!e.is_array() || e.size() != 2) {
              add(p, "expected an edge [[x1, y1], [x2, y2]], got " + describe(e));
              continue;
            }
            auto a = point(e[0], child(p, 0));
            auto b = point(e[1], child(p, 1));
            if (a && b) geometry.roadmap.emplace_back(*a, *b);
          }
        }
      }
      if (const json* ep = optional(*g, "ep_graph")) read_ep_graph(*ep, "/geometry/ep_graph", geometry.ep_graph);
      plan.geometry = std::move(geometry);
    }

    if (const json* v = optional(j, "clearance_profile")) {
      if (!v->is_array()) {
        add("/clearance_profile", "expected an array of [s, clearance] pairs, got " + describe(*v));
      } else {
        for (std::size_t i = 0; i < v->size(); ++i) {
          const json& pair = (*v)[i];
          const std::string p = child("/clearance_profile", i);
          if (!pair.is_array() || pair.size() != 2) {
            add(p, "expected a pair [s, clearance], got " + describe(pair));
            continue;
          }
          auto s = non_negative(pair[0], child(p, 0));
          auto r = number(pair[1], child(p, 1));
          if (s && r) plan.clearance_profile.emplace_back(*s, *r);
        }
      }
    }
    if (const json* v = optional(j, "chain_code")) {
      if (auto code = string(*v, "/chain_code")) {
        const auto bad = code->find_first_not_of("01234567");
        if (bad != std::string::npos) {
          add("/chain_code", "a chain code holds only the digits 0-7, got " + in_quotes(code->substr(bad, 1)) +
                                 " at index " + std::to_string(bad));
        } else {
          plan.chain_code = std::move(*code);
        }
      }
    }
    if (const json* v = optional(j, "cells")) plan.cells = count(*v, "/cells");
    return plan;
  }
};

}  // namespace

Plan plan_from_json(const json& j, const std::string& file) {
  PlanReader reader(file);
  Plan plan = reader.read(j);
  reader.throw_if_any();
  return plan;
}

Plan load_plan(const std::string& path) {
  const std::string text = read_text_file(path);
  return plan_from_json(parse_json(text, path), path);
}

}  // namespace freeway::scenarios
