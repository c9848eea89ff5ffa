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

std::optional<double> num(const json& j) {
  if (j.is_number()) return j.get<double>();
  return std::nullopt;
}

std::optional<double> length_of(const RunRecord& r) {
  return r.found() ? r.plan->length : std::nullopt;
}
std::optional<double> planned_clearance(const RunRecord& r) {
  return r.found() ? r.plan->min_clearance : std::nullopt;
}
std::optional<double> sim_clearance(const RunRecord& r) {
  return r.sim ? r.sim->min_clearance : std::nullopt;
}
std::optional<double> plan_ms(const RunRecord& r) {
  return r.timings.plan_ms;
}
std::optional<double> sim_ms(const RunRecord& r) {
  return r.timings.sim_ms;
}
std::optional<double> vertices(const RunRecord& r) {
  return static_cast<double>(r.world.obstacle_vertices);
}
std::string plan_status(const RunRecord& r) {
  return r.plan ? r.plan->status : std::string();
}
std::string contacts_text(const RunRecord& r) {
  return r.sim && r.sim->contacts ? std::to_string(*r.sim->contacts) : std::string();
}

// ---------------------------------------------------------------------------------------
// CSV

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// A number as the record's JSON writes it; empty when absent.
std::string cell(const std::optional<double>& v) {
  return v ? json(*v).dump() : std::string();
}
template <typename Int>
std::string cell(const std::optional<Int>& v) {
  return v ? std::to_string(*v) : std::string();
}
std::string cell(const std::optional<bool>& v) {
  return v ? (*v ? "true" : "false") : std::string();
}
std::string cell(const std::optional<std::string>& v) {
  return v.value_or(std::string());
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

json aggregate(const std::vector<const RunRecord*>& rs) {
  std::size_t ok = 0, error = 0, timeout = 0, crashed = 0, nfound = 0, npass = 0, nsim = 0, nfree = 0, checked = 0,
              met = 0;
  std::vector<double> len, pc, sc, pm, sm;
  for (const RunRecord* r : rs) {
    const std::string& st = r->status;
    if (st == "ok")
      ++ok;
    else if (st == "timeout")
      ++timeout;
    else if (st == "crashed")
      ++crashed;
    else
      ++error;
    if (r->found()) ++nfound;
    if (r->passed()) ++npass;
    if (r->sim) {
      ++nsim;
      if (r->sim->contacts == std::uint64_t{0}) ++nfree;
    }
    if (r->expect.checked) {
      ++checked;
      if (r->expect.met) ++met;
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

/// Planner labels, or families, in order of first appearance.
template <typename Key>
std::vector<std::string> ordered(const std::vector<RunRecord>& records, Key key) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const RunRecord& r : records) {
    const std::string& k = key(r);
    if (seen.insert(k).second) out.push_back(k);
  }
  return out;
}
const std::string& planner_of(const RunRecord& r) {
  return r.run.planner;
}
const std::string& family_of(const RunRecord& r) {
  return r.run.family;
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

std::string scatter(const std::vector<RunRecord>& records, const std::vector<std::string>& planners) {
  const double W = 620, H = 320, left = 70, right = 20, top = 30, bottom = 50;
  std::vector<double> xs, ys;
  for (const RunRecord& r : records) {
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
  for (const RunRecord& r : records) {
    auto v = vertices(r);
    auto t = plan_ms(r);
    if (!v || !t || !(*t > 0)) continue;
    const auto p = std::find(planners.begin(), planners.end(), r.run.planner) - planners.begin();
    o << "<circle cx='" << x.map(*v) << "' cy='" << y.map(*t) << "' r='3' fill='" << colour(static_cast<std::size_t>(p))
      << "' fill-opacity='0.6'><title>" << esc(r.run.scenario) << ", " << esc(r.run.planner) << ": " << fmt(*t)
      << " ms</title></circle>";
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

std::string summary_csv(const std::vector<RunRecord>& records) {
  std::ostringstream o;
  o << "index,id,scenario,family,planner,method,seed,repeat,status,plan_status,verdict,expect,length,"
       "planned_clearance,sim_clearance,contacts,reached_goal,max_tracking_error,plan_ms,sim_ms,total_ms,obstacles,"
       "obstacle_vertices,nodes,edges,still,video,message\n";
  for (const RunRecord& r : records) {
    const std::optional<PlanRecord>& plan = r.plan;
    const std::optional<SimRecord>& sim = r.sim;
    const std::string expect = r.expect.checked ? (r.expect.met ? "met" : "not met") : "";
    std::vector<std::string> cells = {
        std::to_string(r.run.index),
        r.run.id,
        r.run.scenario,
        r.run.family,
        r.run.planner,
        r.run.method,
        std::to_string(r.run.seed),
        std::to_string(r.run.repeat),
        r.status,
        plan_status(r),
        r.verdict,
        expect,
        cell(length_of(r)),
        cell(planned_clearance(r)),
        cell(sim_clearance(r)),
        contacts_text(r),
        cell(sim ? sim->reached_goal : std::nullopt),
        cell(sim ? sim->max_tracking_error : std::nullopt),
        cell(r.timings.plan_ms),
        cell(r.timings.sim_ms),
        cell(std::optional<double>(r.timings.total_ms)),
        std::to_string(r.world.obstacles),
        std::to_string(r.world.obstacle_vertices),
        cell(plan ? plan->nodes : std::nullopt),
        cell(plan ? plan->edges : std::nullopt),
        cell(r.pictures.still),
        cell(r.pictures.video),
        cell(r.message),
    };
    for (std::size_t i = 0; i < cells.size(); ++i) o << (i ? "," : "") << csv_cell(cells[i]);
    o << "\n";
  }
  return o.str();
}

json summary_json(const std::vector<RunRecord>& records, const json& manifest) {
  std::vector<const RunRecord*> all;
  for (const RunRecord& r : records) all.push_back(&r);
  json s;
  s["format"] = "freeway/sweep-summary@1";
  s["sweep"] = manifest.value("name", "");
  s["runs"] = records.size();
  s["expected_runs"] = manifest.contains("selected") ? manifest["selected"] : json(records.size());
  s["quantiles"] = "linear interpolation between closest ranks (position q (n - 1) of the sorted values)";
  s["overall"] = aggregate(all);
  const auto planners = ordered(records, planner_of);
  const auto families = ordered(records, family_of);
  json by_planner = json::array(), by_family = json::array(), by_both = json::array();
  for (const auto& p : planners) {
    std::vector<const RunRecord*> rs;
    for (const RunRecord& r : records) {
      if (r.run.planner == p) rs.push_back(&r);
    }
    json a = aggregate(rs);
    a["planner"] = p;
    by_planner.push_back(a);
  }
  for (const auto& f : families) {
    std::vector<const RunRecord*> rs;
    for (const RunRecord& r : records) {
      if (r.run.family == f) rs.push_back(&r);
    }
    json a = aggregate(rs);
    a["family"] = f;
    by_family.push_back(a);
  }
  for (const auto& p : planners) {
    for (const auto& f : families) {
      std::vector<const RunRecord*> rs;
      for (const RunRecord& r : records) {
        if (r.run.planner == p && r.run.family == f) rs.push_back(&r);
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

std::string report_html(const std::vector<RunRecord>& records, const json& summary, const json& manifest) {
  const auto planners = ordered(records, planner_of);
  const auto families = ordered(records, family_of);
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
  for (const RunRecord& r : records) {
    auto& c = cells[{r.run.family, r.run.planner}];
    c.second++;
    if (r.passed()) c.first++;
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
  for (const RunRecord& r : records) {
    const auto p =
        static_cast<std::size_t>(std::find(planners.begin(), planners.end(), r.run.planner) - planners.begin());
    if (auto t = plan_ms(r)) times[p].push_back(*t);
    if (auto c = sim_clearance(r)) clearances[p].push_back(*c);
  }
  o << "<h2>Charts</h2>\n<div class='charts'>\n";
  o << box_plot("Planning time per planner", planners, times, true, "planning time, ms");
  o << box_plot("Simulated minimum clearance per planner", planners, clearances, false, "clearance, m");
  o << pass_rate_bars(families, planners, cells);
  o << scatter(records, planners);
  o << "</div>\n";

  std::vector<const RunRecord*> failures;
  for (const RunRecord& r : records) {
    if (!r.passed()) failures.push_back(&r);
  }
  o << "<h2>Failing runs (" << failures.size() << ")</h2>\n";
  constexpr std::size_t kShown = 300;
  if (failures.empty()) o << "<p>Every run passed.</p>\n";
  o << "<div class='runs'>\n";
  for (std::size_t i = 0; i < failures.size() && i < kShown; ++i) {
    const RunRecord& r = *failures[i];
    o << "<div class='run' id='run-" << esc(r.run.id) << "'>";
    if (r.pictures.still) {
      o << "<a href='" << esc(*r.pictures.still) << "'><img loading='lazy' src='" << esc(*r.pictures.still)
        << "' alt='still of run " << esc(r.run.id) << "'></a>";
    }
    o << "<div><b>" << esc(r.run.scenario) << "</b> &middot; " << esc(r.run.family) << " &middot; "
      << esc(r.run.planner) << " &middot; seed " << r.run.seed << "</div>";
    o << "<div>run " << r.run.index << ", id <code>" << esc(r.run.id) << "</code>, status <b>" << esc(r.status)
      << "</b>, plan " << esc(plan_status(r)) << ", verdict <span class='bad'>" << esc(r.verdict) << "</span></div>";
    o << "<ul>";
    for (const std::string& reason : r.reasons) o << "<li>" << esc(reason) << "</li>";
    for (const std::string& f : r.expect.failures) o << "<li>expectation: " << esc(f) << "</li>";
    o << "</ul>";
    if (r.pictures.video) o << "<div><a href='" << esc(*r.pictures.video) << "'>video</a></div>";
    o << "</div>\n";
  }
  o << "</div>\n";
  if (failures.size() > kShown) o << "<p>&hellip; and " << failures.size() - kShown << " more (see summary.csv).</p>\n";

  std::vector<const RunRecord*> pass_videos;
  for (const RunRecord& r : records) {
    if (r.passed() && r.pictures.video) pass_videos.push_back(&r);
  }
  if (!pass_videos.empty()) {
    o << "<h2>Videos of passing runs</h2>\n<ul>\n";
    for (const RunRecord* r : pass_videos) {
      o << "<li><a href='" << esc(*r->pictures.video) << "'>" << esc(r->run.scenario) << " &middot; "
        << esc(r->run.planner) << " &middot; seed " << r->run.seed << "</a></li>\n";
    }
    o << "</ul>\n";
  }

  o << "<h2>Every run</h2>\n<details><summary>" << records.size()
    << " runs in run order</summary>\n<table><thead><tr><th>run</th><th>scenario</th><th>family</th><th>planner</th>"
       "<th>seed</th><th>status</th><th>plan</th><th>verdict</th><th>length</th><th>planned clearance</th>"
       "<th>simulated clearance</th><th>contacts</th><th>planning ms</th><th>sim ms</th></tr></thead><tbody>\n";
  for (const RunRecord& r : records) {
    o << "<tr><td>" << r.run.index << "</td><td>" << esc(r.run.scenario) << "</td><td>" << esc(r.run.family)
      << "</td><td>" << esc(r.run.planner) << "</td><td>" << r.run.seed << "</td><td>" << esc(r.status) << "</td><td>"
      << esc(plan_status(r)) << "</td><td class='" << (r.passed() ? "ok" : "bad") << "'>" << esc(r.verdict)
      << "</td><td>" << fmt(length_of(r), 5) << "</td><td>" << fmt(planned_clearance(r)) << "</td><td>"
      << fmt(sim_clearance(r)) << "</td><td>" << esc(contacts_text(r)) << "</td><td>" << fmt(plan_ms(r)) << "</td><td>"
      << fmt(sim_ms(r)) << "</td></tr>\n";
  }
  o << "</tbody></table></details>\n";
  o << "<p style='font-size:12px;color:#666'>Medians and 95th percentiles interpolate linearly between closest ranks. "
       "Found: the planner returned a path. Pass: the path was executed in Box2D without contact, within the required "
       "clearance, and reached the goal. Collision-free: share of simulated runs without any contact.</p>\n";
  o << "</body></html>\n";
  return o.str();
}

bool write_reports(const std::string& dir, const std::vector<RunRecord>& records, const json& manifest,
                   std::ostream& err) {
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
  const std::vector<RunRecord> records = read_results(dir, err);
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
