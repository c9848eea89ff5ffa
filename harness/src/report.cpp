// Reports of a sweep folder: summary.csv, summary.json, report.html and the OMPL logs.

#include "freeway/harness/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "freeway/harness/commands.hpp"
#include "freeway/harness/ompl_log.hpp"
#include "freeway/harness/sweep.hpp"
#include "freeway/scenarios/load.hpp"
#include "harness_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
namespace fs = std::filesystem;

std::optional<double> quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

namespace {

const json& at(const json& j, const char* key) {
  static const json null;
  if (!j.is_object()) return null;
  auto it = j.find(key);
  return it == j.end() ? null : *it;
}

std::optional<double> num(const json& j) {
  if (j.is_number()) return j.get<double>();
  return std::nullopt;
}

bool found(const json& r) {
  return at(at(r, "plan"), "status") == "found";
}
bool simulated(const json& r) {
  return at(r, "sim").is_object();
}
bool passed(const json& r) {
  return r.value("status", "") == "ok" && r.value("verdict", "") == "pass";
}
bool failing(const json& r) {
  return !passed(r);
}

std::optional<double> length_of(const json& r) {
  return found(r) ? num(at(at(r, "plan"), "length")) : std::nullopt;
}
std::optional<double> planned_clearance(const json& r) {
  return found(r) ? num(at(at(r, "plan"), "min_clearance")) : std::nullopt;
}
std::optional<double> sim_clearance(const json& r) {
  return num(at(at(r, "sim"), "min_clearance"));
}
std::optional<double> plan_ms(const json& r) {
  return num(at(at(r, "timings"), "plan_ms"));
}
std::optional<double> sim_ms(const json& r) {
  return num(at(at(r, "timings"), "sim_ms"));
}
std::optional<double> vertices(const json& r) {
  return num(at(at(r, "world"), "obstacle_vertices"));
}

// ---------------------------------------------------------------------------------------
// CSV

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string cell(const json& j) {
  if (j.is_null()) return "";
  if (j.is_string()) return j.get<std::string>();
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  return j.dump();
}

// ---------------------------------------------------------------------------------------
// Aggregates

json stats_of(const std::vector<double>& v) {
  if (v.empty()) return {{"n", 0}, {"median", nullptr}, {"p95", nullptr}, {"min", nullptr}, {"max", nullptr}};
  return {{"n", v.size()},
          {"median", *quantile(v, 0.5)},
          {"p95", *quantile(v, 0.95)},
          {"min", *std::min_element(v.begin(), v.end())},
          {"max", *std::max_element(v.begin(), v.end())}};
}

json aggregate(const std::vector<const json*>& rs) {
  std::size_t ok = 0, error = 0, timeout = 0, crashed = 0, nfound = 0, npass = 0, nsim = 0, nfree = 0, checked = 0,
              met = 0;
  std::vector<double> len, pc, sc, pm, sm;
  for (const json* r : rs) {
    const std::string st = r->value("status", "");
    if (st == "ok")
      ++ok;
    else if (st == "timeout")
      ++timeout;
    else if (st == "crashed")
      ++crashed;
    else
      ++error;
    if (found(*r)) ++nfound;
    if (passed(*r)) ++npass;
    if (simulated(*r)) {
      ++nsim;
      if (at(at(*r, "sim"), "contacts") == 0) ++nfree;
    }
    if (at(at(*r, "expect"), "checked") == true) {
      ++checked;
      if (at(at(*r, "expect"), "met") == true) ++met;
    }
    if (auto v = length_of(*r)) len.push_back(*v);
    if (auto v = planned_clearance(*r)) pc.push_back(*v);
    if (auto v = sim_clearance(*r)) sc.push_back(*v);
    if (auto v = plan_ms(*r)) pm.push_back(*v);
    if (auto v = sim_ms(*r)) sm.push_back(*v);
  }
  const double n = static_cast<double>(rs.size());
  auto rate = [](std::size_t a, double b) { return b > 0 ? json(static_cast<double>(a) / b) : json(nullptr); };
  return {{"runs", rs.size()},
          {"status", {{"ok", ok}, {"error", error}, {"timeout", timeout}, {"crashed", crashed}}},
          {"found", nfound},
          {"success_rate", rate(nfound, n)},
          {"pass", npass},
          {"pass_rate", rate(npass, n)},
          {"simulated", nsim},
          {"collision_free", nfree},
          {"collision_free_rate", rate(nfree, static_cast<double>(nsim))},
          {"expectations", {{"checked", checked}, {"met", met}}},
          {"length", stats_of(len)},
          {"planned_clearance", stats_of(pc)},
          {"sim_clearance", stats_of(sc)},
          {"plan_ms", stats_of(pm)},
          {"sim_ms", stats_of(sm)}};
}

/// Keys in order of first appearance.
std::vector<std::string> ordered(const std::vector<json>& records, const char* key) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const json& r : records) {
    const std::string k = r.value(key, "");
    if (seen.insert(k).second) out.push_back(k);
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// HTML and SVG

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fmt(std::optional<double> v, int digits = 3) {
  if (!v) return "&ndash;";
  std::ostringstream o;
  o << std::setprecision(digits) << *v;
  return o.str();
}

std::string fmt_json(const json& j, int digits = 3) {
  return fmt(num(j), digits);
}

std::string percent(const json& j) {
  if (!j.is_number()) return "&ndash;";
  std::ostringstream o;
  o << std::fixed << std::setprecision(0) << 100.0 * j.get<double>() << "%";
  return o.str();
}

const char* colour(std::size_t i) {
  static const char* c[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return c[i % 8];
}

struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  double px_lo = 0, px_hi = 1;  // pixel positions of lo and hi
  double map(double v) const {
    double t;
    if (log) {
      t = (std::log10(std::max(v, lo)) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
    } else {
      t = (v - lo) / (hi - lo);
    }
    return px_lo + std::clamp(t, -0.05, 1.05) * (px_hi - px_lo);
  }
  std::vector<double> ticks() const {
    std::vector<double> out;
    if (log) {
      for (double p = std::floor(std::log10(lo)); p <= std::ceil(std::log10(hi)) + 1e-9; p += 1) {
        const double v = std::pow(10.0, p);
        if (v >= lo * 0.999 && v <= hi * 1.001) out.push_back(v);
      }
      return out;
    }
    const double span = hi - lo;
    const double raw = span / 5;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
      if (raw <= m * mag) {
        step = m * mag;
        break;
      }
    }
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push_back(v);
    return out;
  }
};

Axis value_axis(const std::vector<double>& all, bool log, double px_lo, double px_hi) {
  Axis a;
  a.log = log;
  a.px_lo = px_lo;
  a.px_hi = px_hi;
  std::vector<double> v;
  for (double x : all) {
    if (std::isfinite(x) && (!log || x > 0)) v.push_back(x);
  }
  if (v.empty()) {
    a.lo = log ? 0.1 : 0;
    a.hi = log ? 10 : 1;
    return a;
  }
  const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
  if (log) {
    a.lo = std::pow(10.0, std::floor(std::log10(*mn)));
    a.hi = std::pow(10.0, std::ceil(std::log10(*mx)));
    if (a.hi <= a.lo) a.hi = a.lo * 10;
  } else {
    a.lo = std::min(0.0, *mn);
    a.hi = *mx > a.lo ? *mx * 1.05 : a.lo + 1;
  }
  return a;
}

std::string y_grid(const Axis& y, double x0, double x1, const std::string& unit) {
  std::ostringstream o;
  for (double t : y.ticks()) {
    const double py = y.map(t);
    o << "<line x1='" << x0 << "' x2='" << x1 << "' y1='" << py << "' y2='" << py << "' class='grid'/>"
      << "<text x='" << x0 - 6 << "' y='" << py + 4 << "' text-anchor='end' class='tick'>" << fmt(t, 6) << "</text>";
  }
  o << "<text x='14' y='" << (y.px_lo + y.px_hi) / 2 << "' transform='rotate(-90 14 " << (y.px_lo + y.px_hi) / 2
    << ")' text-anchor='middle' class='axis'>" << esc(unit) << "</text>";
  return o.str();
}

/// A label under a chart's x axis, centred, broken before each "(" into lines of its
/// own (planner labels such as "ep(objective=max-clearance)" are long).
std::string x_label(double x, double y, const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char c : text) {
    if (c == '(' && !line.empty()) {
      while (!line.empty() && line.back() == ' ') line.pop_back();
      lines.push_back(line);
      line.clear();
    }
    line += c;
  }
  if (!line.empty()) lines.push_back(line);
  std::ostringstream o;
  o << "<text x='" << x << "' y='" << y << "' text-anchor='middle' class='tick' font-size='10'>";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    o << "<tspan x='" << x << "' dy='" << (i == 0 ? 0 : 12) << "'>" << esc(lines[i]) << "</tspan>";
  }
  o << "</text>";
  return o.str();
}

/// Box plot per group: box from the first to the third quartile, line at the median,
/// whiskers to the extremes, every value as a faint dot.
std::string box_plot(const std::string& title, const std::vector<std::string>& groups,
                     const std::vector<std::vector<double>>& values, bool log, const std::string& unit) {
  const double W = 620, H = 320, left = 70, right = 20, top = 30, bottom = 90;
  std::vector<double> all;
  for (const auto& v : values) all.insert(all.end(), v.begin(), v.end());
  const Axis y = value_axis(all, log, H - bottom, top);
  std::ostringstream o;
  o << "<figure><svg viewBox='0 0 " << W << " " << H << "' width='" << W << "' height='" << H << "'>";
  o << "<text x='" << W / 2 << "' y='18' text-anchor='middle' class='title'>" << esc(title) << "</text>";
  o << y_grid(y, left, W - right, unit);
  const double slot = (W - left - right) / std::max<std::size_t>(1, groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const double cx = left + slot * (i + 0.5), half = std::min(40.0, slot * 0.3);
    std::vector<double> v;
    for (double x : values[i]) {
      if (std::isfinite(x) && (!log || x > 0)) v.push_back(x);
    }
    if (!v.empty()) {
      const double q1 = y.map(*quantile(v, 0.25)), q2 = y.map(*quantile(v, 0.5)), q3 = y.map(*quantile(v, 0.75));
      const double lo = y.map(*std::min_element(v.begin(), v.end())), hi = y.map(*std::max_element(v.begin(), v.end()));
      o << "<line x1='" << cx << "' x2='" << cx << "' y1='" << lo << "' y2='" << hi << "' stroke='#555'/>";
      o << "<line x1='" << cx - half / 2 << "' x2='" << cx + half / 2 << "' y1='" << lo << "' y2='" << lo
        << "' stroke='#555'/><line x1='" << cx - half / 2 << "' x2='" << cx + half / 2 << "' y1='" << hi << "' y2='"
        << hi << "' stroke='#555'/>";
      o << "<rect x='" << cx - half << "' y='" << std::min(q1, q3) << "' width='" << 2 * half << "' height='"
        << std::max(1.0, std::fabs(q1 - q3)) << "' fill='" << colour(i) << "' fill-opacity='0.35' stroke='" << colour(i)
        << "'/>";
      o << "<line x1='" << cx - half << "' x2='" << cx + half << "' y1='" << q2 << "' y2='" << q2
        << "' stroke='#000' stroke-width='2'/>";
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double jitter = ((k * 7919) % 101) / 100.0 - 0.5;
        o << "<circle cx='" << cx + jitter * half * 1.6 << "' cy='" << y.map(v[k]) << "' r='1.6' fill='" << colour(i)
          << "' fill-opacity='0.5'/>";
      }
    }
    o << x_label(cx, H - bottom + 16, groups[i] + " (n=" + std::to_string(v.size()) + ")");
  }
  o << "</svg><figcaption>" << esc(title) << ": box = quartiles, bar = median, whiskers = min and max"
    << (log ? ", log scale" : "") << ".</figcaption></figure>\n";
  return o.str();
}

/// Grouped bars: one group per family, one bar per planner, height = pass rate.
std::string pass_rate_bars(
    const std::vector<std::string>& families, const std::vector<std::string>& planners,
    const std::map<std::pair<std::string, std::string>, std::pair<std::size_t, std::size_t>>& cells) {
  const double W = 620, H = 320, left = 60, right = 20, top = 30, bottom = 90;
  Axis y;
  y.lo = 0;
  y.hi = 1;
  y.px_lo = H - bottom;
  y.px_hi = top;
  std::ostringstream o;
  o << "<figure><svg viewBox='0 0 " << W << " " << H << "' width='" << W << "' height='" << H << "'>";
  o << "<text x='" << W / 2 << "' y='18' text-anchor='middle' class='title'>Pass rate per family</text>";
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const double py = y.map(t);
    o << "<line x1='" << left << "' x2='" << W - right << "' y1='" << py << "' y2='" << py << "' class='grid'/>"
      << "<text x='" << left - 6 << "' y='" << py + 4 << "' text-anchor='end' class='tick'>" << t * 100 << "%</text>";
  }
  const double slot = (W - left - right) / std::max<std::size_t>(1, families.size());
  const double bar = std::min(24.0, slot * 0.8 / std::max<std::size_t>(1, planners.size()));
  for (std::size_t f = 0; f < families.size(); ++f) {
    const double x0 = left + slot * f + (slot - bar * planners.size()) / 2;
    for (std::size_t p = 0; p < planners.size(); ++p) {
      auto it = cells.find({families[f], planners[p]});
      if (it == cells.end() || it->second.second == 0) continue;
      const double rate = static_cast<double>(it->second.first) / static_cast<double>(it->second.second);
      const double py = y.map(rate);
      o << "<rect x='" << x0 + bar * p << "' y='" << py << "' width='" << bar - 2 << "' height='"
        << std::max(0.5, y.map(0) - py) << "' fill='" << colour(p) << "'><title>" << esc(families[f]) << ", "
        << esc(planners[p]) << ": " << it->second.first << " of " << it->second.second << " pass</title></rect>";
    }
    o << x_label(left + slot * (f + 0.5), H - bottom + 16, families[f]);
  }
  o << "</svg><figcaption>Share of runs that passed the physics-verified execution, per scenario family and "
       "planner:";
  for (std::size_t p = 0; p < planners.size(); ++p) {
    o << " <span style='display:inline-block;width:10px;height:10px;background:" << colour(p) << "'></span> "
      << esc(planners[p]);
  }
  o << ".</figcaption></figure>\n";
  return o.str();
}

std::string scatter(const std::vector<json>& records, const std::vector<std::string>& planners) {
  const double W = 620, H = 320, left = 70, right = 20, top = 30, bottom = 50;
  std::vector<double> xs, ys;
  for (const json& r : records) {
    if (auto v = vertices(r)) xs.push_back(*v);
    if (auto t = plan_ms(r)) ys.push_back(*t);
  }
  Axis x = value_axis(xs, false, left, W - right);
  const Axis y = value_axis(ys, true, H - bottom, top);
  std::ostringstream o;
  o << "<figure><svg viewBox='0 0 " << W << " " << H << "' width='" << W << "' height='" << H << "'>";
  o << "<text x='" << W / 2
    << "' y='18' text-anchor='middle' class='title'>Planning time against obstacle vertices</text>";
  o << y_grid(y, left, W - right, "planning time, ms");
  for (double t : x.ticks()) {
    o << "<text x='" << x.map(t) << "' y='" << H - bottom + 16 << "' text-anchor='middle' class='tick'>" << fmt(t, 6)
      << "</text>";
  }
  o << "<text x='" << (left + W - right) / 2 << "' y='" << H - 12
    << "' text-anchor='middle' class='axis'>obstacle "
       "vertices</text>";
  for (const json& r : records) {
    auto v = vertices(r);
    auto t = plan_ms(r);
    if (!v || !t || !(*t > 0)) continue;
    const auto p = std::find(planners.begin(), planners.end(), r.value("planner", "")) - planners.begin();
    o << "<circle cx='" << x.map(*v) << "' cy='" << y.map(*t) << "' r='3' fill='" << colour(static_cast<std::size_t>(p))
      << "' fill-opacity='0.6'><title>" << esc(r.value("scenario", "")) << ", " << esc(r.value("planner", "")) << ": "
      << fmt(*t) << " ms</title></circle>";
  }
  for (std::size_t p = 0; p < planners.size(); ++p) {
    o << "<rect x='" << left + 10 << "' y='" << top + 4 + 16 * p << "' width='10' height='10' fill='" << colour(p)
      << "'/><text x='" << left + 26 << "' y='" << top + 13 + 16 * p << "' class='tick'>" << esc(planners[p])
      << "</text>";
  }
  o << "</svg><figcaption>Planning time (log scale) of every run against the number of obstacle vertices of its "
       "scenario.</figcaption></figure>\n";
  return o.str();
}

std::string aggregate_table(const std::string& key_title, const json& rows, const char* key) {
  std::ostringstream o;
  o << "<table><thead><tr><th>" << esc(key_title)
    << "</th><th>runs</th><th>found</th><th>pass</th><th>collision-free</th><th>errors</th>"
       "<th>length median</th><th>length p95</th><th>planned clearance median</th><th>simulated clearance median</th>"
       "<th>simulated clearance p95</th><th>planning ms median</th><th>planning ms p95</th><th>sim ms median</th>"
       "</tr></thead><tbody>\n";
  for (const json& row : rows) {
    const json& st = row["status"];
    const std::size_t errors = st.value("error", 0) + st.value("timeout", 0) + st.value("crashed", 0);
    o << "<tr><td>" << esc(row.value(key, "")) << "</td><td>" << row["runs"] << "</td><td>"
      << percent(row["success_rate"]) << "</td><td>" << percent(row["pass_rate"]) << "</td><td>"
      << percent(row["collision_free_rate"]) << "</td><td>" << errors << "</td><td>"
      << fmt_json(row["length"]["median"], 4) << "</td><td>" << fmt_json(row["length"]["p95"], 4) << "</td><td>"
      << fmt_json(row["planned_clearance"]["median"]) << "</td><td>" << fmt_json(row["sim_clearance"]["median"])
      << "</td><td>" << fmt_json(row["sim_clearance"]["p95"]) << "</td><td>" << fmt_json(row["plan_ms"]["median"])
      << "</td><td>" << fmt_json(row["plan_ms"]["p95"]) << "</td><td>" << fmt_json(row["sim_ms"]["median"])
      << "</td></tr>\n";
  }
  o << "</tbody></table>\n";
  return o.str();
}

}  // namespace

std::string summary_csv(const std::vector<json>& records) {
  std::ostringstream o;
  o << "index,id,scenario,family,planner,method,seed,repeat,status,plan_status,verdict,expect,length,"
       "planned_clearance,sim_clearance,contacts,reached_goal,max_tracking_error,plan_ms,sim_ms,total_ms,obstacles,"
       "obstacle_vertices,nodes,edges,still,video,message\n";
  for (const json& r : records) {
    const json& plan = at(r, "plan");
    const json& sim = at(r, "sim");
    const json& t = at(r, "timings");
    const json& e = at(r, "expect");
    const std::string expect = at(e, "checked") == true ? (at(e, "met") == true ? "met" : "not met") : "";
    std::vector<std::string> cells = {
        cell(at(r, "index")),
        cell(at(r, "id")),
        cell(at(r, "scenario")),
        cell(at(r, "family")),
        cell(at(r, "planner")),
        cell(at(r, "method")),
        cell(at(r, "seed")),
        cell(at(r, "repeat")),
        cell(at(r, "status")),
        cell(at(plan, "status")),
        cell(at(r, "verdict")),
        expect,
        found(r) ? cell(at(plan, "length")) : "",
        found(r) ? cell(at(plan, "min_clearance")) : "",
        cell(at(sim, "min_clearance")),
        cell(at(sim, "contacts")),
        cell(at(sim, "reached_goal")),
        cell(at(sim, "max_tracking_error")),
        cell(at(t, "plan_ms")),
        cell(at(t, "sim_ms")),
        cell(at(t, "total_ms")),
        cell(at(at(r, "world"), "obstacles")),
        cell(at(at(r, "world"), "obstacle_vertices")),
        cell(at(at(plan, "stats"), "nodes")),
        cell(at(at(plan, "stats"), "edges")),
        cell(at(r, "still")),
        cell(at(r, "video")),
        cell(at(r, "message")),
    };
    for (std::size_t i = 0; i < cells.size(); ++i) o << (i ? "," : "") << csv_cell(cells[i]);
    o << "\n";
  }
  return o.str();
}

json summary_json(const std::vector<json>& records, const json& manifest) {
  std::vector<const json*> all;
  for (const json& r : records) all.push_back(&r);
  json s;
  s["format"] = "freeway/sweep-summary@1";
  s["sweep"] = manifest.value("name", "");
  s["runs"] = records.size();
  s["expected_runs"] = manifest.contains("selected") ? manifest["selected"] : json(records.size());
  s["quantiles"] = "linear interpolation between closest ranks (position q (n - 1) of the sorted values)";
  s["overall"] = aggregate(all);
  const auto planners = ordered(records, "planner");
  const auto families = ordered(records, "family");
  json by_planner = json::array(), by_family = json::array(), by_both = json::array();
  for (const auto& p : planners) {
    std::vector<const json*> rs;
    for (const json& r : records) {
      if (r.value("planner", "") == p) rs.push_back(&r);
    }
    json a = aggregate(rs);
    a["planner"] = p;
    by_planner.push_back(a);
  }
  for (const auto& f : families) {
    std::vector<const json*> rs;
    for (const json& r : records) {
      if (r.value("family", "") == f) rs.push_back(&r);
    }
    json a = aggregate(rs);
    a["family"] = f;
    by_family.push_back(a);
  }
  for (const auto& p : planners) {
    for (const auto& f : families) {
      std::vector<const json*> rs;
      for (const json& r : records) {
        if (r.value("planner", "") == p && r.value("family", "") == f) rs.push_back(&r);
      }
      if (rs.empty()) continue;
      json a = aggregate(rs);
      a["planner"] = p;
      a["family"] = f;
      by_both.push_back(a);
    }
  }
  s["by_planner"] = by_planner;
  s["by_family"] = by_family;
  s["by_planner_family"] = by_both;
  return s;
}

std::string report_html(const std::vector<json>& records, const json& summary, const json& manifest) {
  const auto planners = ordered(records, "planner");
  const auto families = ordered(records, "family");
  const json& overall = summary["overall"];
  std::ostringstream o;
  const std::string name = manifest.value("name", summary.value("sweep", "sweep"));
  o << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>freeway sweep " << esc(name)
    << "</title>\n<style>\n"
       "body{font-family:system-ui,sans-serif;margin:24px;color:#222;max-width:1320px}"
       "h1{font-size:22px}h2{font-size:18px;margin-top:32px;border-bottom:1px solid #ddd}"
       "table{border-collapse:collapse;font-size:13px;margin:8px 0}"
       "th,td{border:1px solid #ccc;padding:3px 7px;text-align:right}th{background:#f3f3f3}"
       "td:first-child,th:first-child{text-align:left}"
       ".charts{display:flex;flex-wrap:wrap;gap:12px}figure{margin:0;border:1px solid #e3e3e3;padding:6px;"
       "flex:1 1 520px;max-width:640px}figure svg{width:100%;height:auto}"
       "figcaption{font-size:12px;color:#555;max-width:620px}"
       "svg .grid{stroke:#e6e6e6}svg .tick{font-size:11px;fill:#444}svg .axis{font-size:12px;fill:#222}"
       "svg .title{font-size:14px;font-weight:600}"
       ".runs{display:flex;flex-wrap:wrap;gap:12px}.run{border:1px solid #ddd;padding:8px;width:420px;font-size:13px}"
       ".run img{width:100%;border:1px solid #eee}.bad{color:#b00}.ok{color:#070}"
       "ul{margin:4px 0;padding-left:18px}code{font-size:12px}\n"
       "</style></head><body>\n";
  o << "<h1>Sweep <code>" << esc(name) << "</code></h1>\n";
  if (!manifest.value("description", "").empty()) o << "<p>" << esc(manifest.value("description", "")) << "</p>\n";
  const json& st = overall["status"];
  o << "<p>" << records.size() << " runs";
  if (manifest.contains("selected") && manifest["selected"].is_number() && manifest["selected"] != records.size()) {
    o << " of " << manifest["selected"] << " selected";
  }
  if (manifest.contains("runs"))
    o << " (sweep of " << manifest["runs"] << " runs, shard " << esc(manifest.value("shard", "1/1")) << ")";
  o << "; started " << esc(manifest.value("started", "?")) << ". <span class='ok'>" << overall["pass"]
    << " pass</span>, <span class='bad'>" << records.size() - overall["pass"].get<std::size_t>() << " fail</span> (of "
    << "which " << st["error"] << " errors, " << st["timeout"] << " timeouts, " << st["crashed"]
    << " crashed). Found rate " << percent(overall["success_rate"]) << ", pass rate " << percent(overall["pass_rate"])
    << ", collision-free rate " << percent(overall["collision_free_rate"]) << " of the " << overall["simulated"]
    << " simulated runs.</p>\n";
  o << "<p>Files: <a href='summary.csv'>summary.csv</a> &middot; <a href='summary.json'>summary.json</a> &middot; "
       "<a href='results.jsonl'>results.jsonl</a> &middot; OMPL benchmark logs in <a href='ompl/'>ompl/</a>.</p>\n";

  o << "<h2>By planner</h2>\n" << aggregate_table("planner", summary["by_planner"], "planner");
  o << "<h2>By scenario family</h2>\n" << aggregate_table("family", summary["by_family"], "family");

  std::map<std::pair<std::string, std::string>, std::pair<std::size_t, std::size_t>> cells;
  for (const json& r : records) {
    auto& c = cells[{r.value("family", ""), r.value("planner", "")}];
    c.second++;
    if (passed(r)) c.first++;
  }
  o << "<h2>Pass rate by family and planner</h2>\n<table><thead><tr><th>family</th>";
  for (const auto& p : planners) o << "<th>" << esc(p) << "</th>";
  o << "</tr></thead><tbody>\n";
  for (const auto& f : families) {
    o << "<tr><td>" << esc(f) << "</td>";
    for (const auto& p : planners) {
      auto it = cells.find({f, p});
      if (it == cells.end()) {
        o << "<td>&ndash;</td>";
      } else {
        o << "<td>" << it->second.first << "/" << it->second.second << "</td>";
      }
    }
    o << "</tr>\n";
  }
  o << "</tbody></table>\n";

  std::vector<std::vector<double>> times(planners.size()), clearances(planners.size());
  for (const json& r : records) {
    const auto p = static_cast<std::size_t>(std::find(planners.begin(), planners.end(), r.value("planner", "")) -
                                            planners.begin());
    if (auto t = plan_ms(r)) times[p].push_back(*t);
    if (auto c = sim_clearance(r)) clearances[p].push_back(*c);
  }
  o << "<h2>Charts</h2>\n<div class='charts'>\n";
  o << box_plot("Planning time per planner", planners, times, true, "planning time, ms");
  o << box_plot("Simulated minimum clearance per planner", planners, clearances, false, "clearance, m");
  o << pass_rate_bars(families, planners, cells);
  o << scatter(records, planners);
  o << "</div>\n";

  std::vector<const json*> failures;
  for (const json& r : records) {
    if (failing(r)) failures.push_back(&r);
  }
  o << "<h2>Failing runs (" << failures.size() << ")</h2>\n";
  constexpr std::size_t kShown = 300;
  if (failures.empty()) o << "<p>Every run passed.</p>\n";
  o << "<div class='runs'>\n";
  for (std::size_t i = 0; i < failures.size() && i < kShown; ++i) {
    const json& r = *failures[i];
    o << "<div class='run' id='run-" << esc(r.value("id", "")) << "'>";
    if (r.contains("still")) {
      o << "<a href='" << esc(r.value("still", "")) << "'><img loading='lazy' src='" << esc(r.value("still", ""))
        << "' alt='still of run " << esc(r.value("id", "")) << "'></a>";
    }
    o << "<div><b>" << esc(r.value("scenario", "")) << "</b> &middot; " << esc(r.value("family", "")) << " &middot; "
      << esc(r.value("planner", "")) << " &middot; seed " << at(r, "seed") << "</div>";
    o << "<div>run " << at(r, "index") << ", id <code>" << esc(r.value("id", "")) << "</code>, status <b>"
      << esc(r.value("status", "")) << "</b>, plan " << esc(cell(at(at(r, "plan"), "status")))
      << ", verdict <span class='bad'>" << esc(r.value("verdict", "")) << "</span></div>";
    o << "<ul>";
    for (const json& reason : at(r, "reasons"))
      o << "<li>" << esc(reason.is_string() ? reason.get<std::string>() : reason.dump()) << "</li>";
    for (const json& f : at(at(r, "expect"), "failures"))
      o << "<li>expectation: " << esc(f.get<std::string>()) << "</li>";
    o << "</ul>";
    if (r.contains("video")) o << "<div><a href='" << esc(r.value("video", "")) << "'>video</a></div>";
    o << "</div>\n";
  }
  o << "</div>\n";
  if (failures.size() > kShown) o << "<p>&hellip; and " << failures.size() - kShown << " more (see summary.csv).</p>\n";

  std::vector<const json*> pass_videos;
  for (const json& r : records) {
    if (passed(r) && r.contains("video")) pass_videos.push_back(&r);
  }
  if (!pass_videos.empty()) {
    o << "<h2>Videos of passing runs</h2>\n<ul>\n";
    for (const json* r : pass_videos) {
      o << "<li><a href='" << esc(r->value("video", "")) << "'>" << esc(r->value("scenario", "")) << " &middot; "
        << esc(r->value("planner", "")) << " &middot; seed " << at(*r, "seed") << "</a></li>\n";
    }
    o << "</ul>\n";
  }

  o << "<h2>Every run</h2>\n<details><summary>" << records.size()
    << " runs in run order</summary>\n<table><thead><tr><th>run</th><th>scenario</th><th>family</th><th>planner</th>"
       "<th>seed</th><th>status</th><th>plan</th><th>verdict</th><th>length</th><th>planned clearance</th>"
       "<th>simulated clearance</th><th>contacts</th><th>planning ms</th><th>sim ms</th></tr></thead><tbody>\n";
  for (const json& r : records) {
    o << "<tr><td>" << at(r, "index") << "</td><td>" << esc(r.value("scenario", "")) << "</td><td>"
      << esc(r.value("family", "")) << "</td><td>" << esc(r.value("planner", "")) << "</td><td>" << at(r, "seed")
      << "</td><td>" << esc(r.value("status", "")) << "</td><td>" << esc(cell(at(at(r, "plan"), "status")))
      << "</td><td class='" << (passed(r) ? "ok" : "bad") << "'>" << esc(r.value("verdict", "")) << "</td><td>"
      << fmt(length_of(r), 5) << "</td><td>" << fmt(planned_clearance(r)) << "</td><td>" << fmt(sim_clearance(r))
      << "</td><td>" << esc(cell(at(at(r, "sim"), "contacts"))) << "</td><td>" << fmt(plan_ms(r)) << "</td><td>"
      << fmt(sim_ms(r)) << "</td></tr>\n";
  }
  o << "</tbody></table></details>\n";
  o << "<p style='font-size:12px;color:#666'>Medians and 95th percentiles interpolate linearly between closest ranks. "
       "Found: the planner returned a path. Pass: the path was executed in Box2D without contact, within the required "
       "clearance, and reached the goal. Collision-free: share of simulated runs without any contact.</p>\n";
  o << "</body></html>\n";
  return o.str();
}

bool write_reports(const std::string& dir, const std::vector<json>& records, const json& manifest, std::ostream& err) {
  const fs::path d(dir);
  const json summary = summary_json(records, manifest);
  bool ok = detail::write_file((d / "summary.csv").string(), summary_csv(records), err);
  ok = detail::write_file((d / "summary.json").string(), summary.dump(2) + "\n", err) && ok;
  ok = detail::write_file((d / "report.html").string(), report_html(records, summary, manifest), err) && ok;
  OmplLogInfo info = local_ompl_info();
  info.version = manifest.value("version", "");
  info.date = manifest.value("started", "");
  if (manifest.contains("timeout") && manifest["timeout"].is_number())
    info.time_limit = manifest["timeout"].get<double>();
  ok = write_ompl_logs(dir, records, info, err) && ok;
  return ok;
}

int report(const std::string& dir, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "results.jsonl", ec)) {
    err << "freeway report: " << (fs::path(dir) / "results.jsonl").string() << " not found\n";
    return exit_bad_input;
  }
  const std::vector<json> records = read_results(dir, err);
  json manifest = json::object();
  if (fs::exists(fs::path(dir) / "manifest.json", ec)) {
    try {
      manifest = json::parse(scenarios::read_text_file((fs::path(dir) / "manifest.json").string()));
    } catch (const std::exception& e) {
      err << "freeway report: manifest.json ignored: " << e.what() << "\n";
    }
  }
  if (!write_reports(dir, records, manifest, err)) return exit_bad_input;
  out << "report: " << records.size() << " runs; wrote " << (fs::path(dir) / "report.html").string()
      << ", summary.csv, summary.json and ompl/*.log\n";
  return exit_ok;
}

}  // namespace freeway::harness
