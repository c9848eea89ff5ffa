// The run record (freeway/run@1): its keys and layout, written and read.

#include "freeway/harness/run_record.hpp"

#include "freeway/scenarios/plan_io.hpp"
#include "freeway/sim/execute.hpp"
#include "harness_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;

namespace detail {

json vec_json(Vec2 v) {
  return json::array({v.x, v.y});
}
json pose_json(const Pose& p) {
  return json::array({p.x, p.y, p.theta});
}

}  // namespace detail

namespace {

constexpr const char* kRunFormat = "freeway/run@1";

using detail::pose_json;
using detail::vec_json;

json execution_json(const sim::Execution& e) {
  json j;
  j["dt"] = e.dt;
  j["steps"] = e.steps;
  j["sim_time"] = e.sim_time;
  j["reference_duration"] = e.reference_duration;
  j["time_limit"] = e.time_limit;
  j["control"] = e.control;
  j["disturbance"] = e.disturbance;
  j["skin"] = e.skin;
  if (e.point_robot_radius) j["point_robot_radius"] = *e.point_robot_radius;
  j["contacts"] = e.contacts;
  j["contact_steps"] = e.contact_steps;
  if (e.first_contact) {
    j["first_contact"] = {
        {"t", e.first_contact->t}, {"point", vec_json(e.first_contact->point)}, {"name", e.first_contact->obstacle}};
  } else {
    j["first_contact"] = nullptr;
  }
  json by = json::array();
  for (const auto& c : e.contacts_by_obstacle) {
    by.push_back({{"name", c.obstacle}, {"count", c.count}, {"first_t", c.first_t}});
  }
  j["contacts_by_obstacle"] = by;
  j["min_clearance"] = e.min_clearance;
  j["min_clearance_at"] = {{"t", e.min_clearance_at.t},
                           {"robot", vec_json(e.min_clearance_at.robot_point)},
                           {"obstacle", vec_json(e.min_clearance_at.obstacle_point)},
                           {"name", e.min_clearance_at.obstacle}};
  j["required_clearance"] = e.required_clearance;
  j["allowed_tracking_error"] = e.allowed_tracking_error;
  j["max_step_displacement"] = e.max_step_displacement;
  j["continuity_bound"] = e.continuity_bound;
  j["substepped_steps"] = e.substepped_steps;
  j["max_tracking_error"] = e.max_tracking_error;
  j["rms_tracking_error"] = e.rms_tracking_error;
  j["reached_goal"] = e.reached_goal;
  j["final_pose"] = pose_json(e.final_pose);
  j["goal_position_error"] = e.goal_position_error;
  j["goal_angle_error"] = e.goal_angle_error;
  if (e.waiting_time) {
    j["time_to_goal"] = e.time_to_goal ? json(*e.time_to_goal) : json(nullptr);
    j["waiting_time"] = *e.waiting_time;
    json approach = json::array();
    for (const sim::ClosestApproach& a : e.closest_approach) {
      approach.push_back({{"name", a.obstacle}, {"distance", a.distance}, {"t", a.t}});
    }
    j["closest_approach"] = std::move(approach);
  }
  if (!e.notes.empty()) j["notes"] = e.notes;
  return j;
}

// The values the reports read from the plan and sim documents, taken as leniently as
// the reports always have: a value of another kind counts as absent.

const json& member(const json& j, const char* key) {
  static const json null;
  if (!j.is_object()) return null;
  auto it = j.find(key);
  return it == j.end() ? null : *it;
}

std::optional<double> number(const json& j) {
  if (j.is_number()) return j.get<double>();
  return std::nullopt;
}

std::optional<std::uint64_t> count(const json& j) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(j.get<std::int64_t>());
  return std::nullopt;
}

PlanRecord plan_summary(json document) {
  PlanRecord p;
  const json& status = member(document, "status");
  if (status.is_string()) p.status = status.get<std::string>();
  p.length = number(member(document, "length"));
  p.min_clearance = number(member(document, "min_clearance"));
  if (member(document, "waypoints").is_array()) p.waypoints = member(document, "waypoints").size();
  if (const json& times = member(document, "times"); times.is_array() && !times.empty()) {
    p.arrival_time = number(times.back());
  }
  p.nodes = count(member(member(document, "stats"), "nodes"));
  p.edges = count(member(member(document, "stats"), "edges"));
  p.document = std::move(document);
  return p;
}

SimRecord sim_summary(json document) {
  SimRecord s;
  s.min_clearance = number(member(document, "min_clearance"));
  s.contacts = count(member(document, "contacts"));
  if (member(document, "reached_goal").is_boolean()) s.reached_goal = member(document, "reached_goal").get<bool>();
  s.max_tracking_error = number(member(document, "max_tracking_error"));
  s.time_to_goal = number(member(document, "time_to_goal"));
  s.waiting_time = number(member(document, "waiting_time"));
  if (member(document, "closest_approach").is_array()) {
    for (const json& a : member(document, "closest_approach")) {
      const json& name = member(a, "name");
      const auto d = number(member(a, "distance"));
      const auto t = number(member(a, "t"));
      if (name.is_string() && d && t) s.closest_approach.push_back({name.get<std::string>(), *d, *t});
    }
  }
  s.document = std::move(document);
  return s;
}

json param_json(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const double* d = std::get_if<double>(&v)) return *d;
  return std::get<std::string>(v);
}

json optional_number(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

// ---------------------------------------------------------------------------------------
// Reading, with the JSON pointer of a bad value

std::string token(const std::string& key) {
  std::string out;
  for (char c : key) out += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
  return out;
}

/// A JSON object being read at `pointer`.
class Reader {
 public:
  Reader(const json& j, std::string pointer) : j_(j), pointer_(std::move(pointer)) {
    if (!j_.is_object()) fail(pointer_, "object");
  }

  /// The value at `key`, or null when absent.
  const json* find(const char* key) const {
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string at(const char* key) const { return pointer_ + "/" + token(key); }
  Reader object(const char* key) const { return Reader(*find(key), at(key)); }

  void read(const char* key, std::string& out) const {
    if (const json* v = find(key)) {
      if (!v->is_string()) fail(at(key), "string", *v);
      out = v->get<std::string>();
    }
  }
  void read(const char* key, std::optional<std::string>& out) const {
    if (const json* v = find(key); v && !v->is_null()) {
      std::string s;
      read(key, s);
      out = std::move(s);
    }
  }
  void read(const char* key, bool& out) const {
    if (const json* v = find(key)) {
      if (!v->is_boolean()) fail(at(key), "boolean", *v);
      out = v->get<bool>();
    }
  }
  void read(const char* key, double& out) const {
    if (const json* v = find(key)) {
      if (!v->is_number()) fail(at(key), "number", *v);
      out = v->get<double>();
    }
  }
  void read(const char* key, std::optional<double>& out) const {
    if (const json* v = find(key); v && !v->is_null()) {
      double d = 0;
      read(key, d);
      out = d;
    }
  }
  void read(const char* key, std::size_t& out) const {
    if (const json* v = find(key)) {
      if (!v->is_number_unsigned()) fail(at(key), "count (an integer >= 0)", *v);
      out = v->get<std::size_t>();
    }
  }
  void read(const char* key, std::int64_t& out) const {
    if (const json* v = find(key)) {
      if (!v->is_number_integer()) fail(at(key), "integer", *v);
      out = v->get<std::int64_t>();
    }
  }
  void read(const char* key, int& out) const {
    std::int64_t v = out;
    read(key, v);
    out = static_cast<int>(v);
  }
  void read(const char* key, std::vector<std::string>& out) const {
    if (const json* v = find(key)) {
      if (!v->is_array()) fail(at(key), "array of strings", *v);
      out.clear();
      for (std::size_t i = 0; i < v->size(); ++i) {
        if (!(*v)[i].is_string()) fail(at(key) + "/" + std::to_string(i), "string", (*v)[i]);
        out.push_back((*v)[i].get<std::string>());
      }
    }
  }
  void read(const char* key, std::optional<std::vector<std::string>>& out) const {
    if (const json* v = find(key); v && !v->is_null()) {
      std::vector<std::string> s;
      read(key, s);
      out = std::move(s);
    }
  }
  void read(const char* key, ParamMap& out) const {
    if (!find(key)) return;
    const Reader options = object(key);
    out.clear();
    for (const auto& [k, v] : options.j_.items()) {
      if (v.is_boolean()) {
        out[k] = v.get<bool>();
      } else if (v.is_number()) {
        out[k] = v.get<double>();
      } else if (v.is_string()) {
        out[k] = v.get<std::string>();
      } else {
        fail(options.pointer_ + "/" + token(k), "boolean, number or string", v);
      }
    }
  }

  /// A nested object that may be null.
  const json* document(const char* key) const {
    const json* v = find(key);
    if (!v || v->is_null()) return nullptr;
    if (!v->is_object()) fail(at(key), "object or null", *v);
    return v;
  }

  [[noreturn]] static void fail(const std::string& pointer, const std::string& expected, const json& got) {
    throw BadRecord("", pointer, "expected " + expected + ", got " + std::string(got.type_name()));
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& expected) const { fail(pointer, expected, j_); }

  const json& j_;
  std::string pointer_;
};

}  // namespace

PlanRecord PlanRecord::of(const Plan& plan) {
  return plan_summary(scenarios::plan_to_json(plan));
}

SimRecord SimRecord::of(const sim::Execution& e) {
  return sim_summary(execution_json(e));
}

void to_json(json& j, const RunRecord& r) {
  j = json::object();
  j["format"] = kRunFormat;
  j["scenario"] = r.run.scenario;
  j["plan"] = r.plan ? r.plan->document : json(nullptr);
  j["sim"] = r.sim ? r.sim->document : json(nullptr);
  j["verdict"] = r.verdict;
  j["reasons"] = r.reasons;
  if (!r.sweep) return;
  j["index"] = r.run.index;
  j["id"] = r.run.id;
  j["family"] = r.run.family;
  j["origin"] = r.run.origin;
  j["planner"] = r.run.planner;
  j["method"] = r.run.method;
  json options = json::object();
  for (const auto& [k, v] : r.run.options) options[k] = param_json(v);
  j["options"] = std::move(options);
  j["seed"] = r.run.seed;
  j["repeat"] = r.run.repeat;
  j["world"] = {{"obstacles", r.world.obstacles},
                {"obstacle_vertices", r.world.obstacle_vertices},
                {"robot_vertices", r.world.robot_vertices},
                {"robot_radius", r.world.robot_radius}};
  if (r.world.moving_obstacles > 0) j["world"]["moving_obstacles"] = r.world.moving_obstacles;
  j["status"] = r.status;
  if (r.message) j["message"] = *r.message;
  j["expect"] = {{"checked", r.expect.checked}, {"met", r.expect.met}, {"failures", r.expect.failures}};
  j["timings"] = {{"plan_ms", optional_number(r.timings.plan_ms)},
                  {"sim_ms", optional_number(r.timings.sim_ms)},
                  {"render_ms", r.timings.render_ms},
                  {"total_ms", r.timings.total_ms}};
  if (r.pictures.still) j["still"] = *r.pictures.still;
  if (r.pictures.video) j["video"] = *r.pictures.video;
  if (r.pictures.picture_problems) j["picture_problems"] = *r.pictures.picture_problems;
}

void from_json(const json& j, RunRecord& r) {
  r = RunRecord{};
  const Reader in(j, "");
  in.read("scenario", r.run.scenario);
  if (const json* plan = in.document("plan")) r.plan = plan_summary(*plan);
  if (const json* sim = in.document("sim")) r.sim = sim_summary(*sim);
  in.read("verdict", r.verdict);
  in.read("reasons", r.reasons);
  r.sweep = in.find("id") != nullptr;
  if (!r.sweep) return;
  in.read("index", r.run.index);
  in.read("id", r.run.id);
  in.read("family", r.run.family);
  in.read("origin", r.run.origin);
  in.read("planner", r.run.planner);
  in.read("method", r.run.method);
  in.read("options", r.run.options);
  in.read("seed", r.run.seed);
  in.read("repeat", r.run.repeat);
  if (in.find("world")) {
    const Reader w = in.object("world");
    w.read("obstacles", r.world.obstacles);
    w.read("obstacle_vertices", r.world.obstacle_vertices);
    w.read("robot_vertices", r.world.robot_vertices);
    w.read("robot_radius", r.world.robot_radius);
    w.read("moving_obstacles", r.world.moving_obstacles);
  }
  in.read("status", r.status);
  in.read("message", r.message);
  if (in.find("expect")) {
    const Reader e = in.object("expect");
    e.read("checked", r.expect.checked);
    e.read("met", r.expect.met);
    e.read("failures", r.expect.failures);
  }
  if (in.find("timings")) {
    const Reader t = in.object("timings");
    t.read("plan_ms", r.timings.plan_ms);
    t.read("sim_ms", r.timings.sim_ms);
    t.read("render_ms", r.timings.render_ms);
    t.read("total_ms", r.timings.total_ms);
  }
  in.read("still", r.pictures.still);
  in.read("video", r.pictures.video);
  in.read("picture_problems", r.pictures.picture_problems);
}

std::optional<RunRecord> record_from_line(std::string_view line, const std::string& file, std::size_t line_no) {
  const json j = json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("id") || !j["id"].is_string() || !j.contains("index") ||
      !j["index"].is_number_unsigned()) {
    return std::nullopt;
  }
  try {
    return j.get<RunRecord>();
  } catch (const BadRecord& e) {
    throw BadRecord(file + ":" + std::to_string(line_no), e.pointer(), e.reason());
  }
}

json strip_timings(json record) {
  record.erase("timings");
  if (record.contains("plan") && record["plan"].is_object() && record["plan"].contains("stats")) {
    record["plan"]["stats"].erase("preprocess_ms");
    record["plan"]["stats"].erase("query_ms");
  }
  return record;
}

}  // namespace freeway::harness
