// The sweep report page, report.html: the aggregate tables and SVG charts (pass rates,
// box plots, length against clearance), self-contained.

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "freeway/harness/report.hpp"
#include "report_detail.hpp"

namespace freeway::harness {

using namespace report_detail;

namespace {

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

/// The aggregate table; with `moving`, the time-to-goal and waiting columns of a sweep
/// with moving-obstacle runs.
std::string aggregate_table(const std::string& key_title, const json& rows, const char* key, bool moving) {
  std::ostringstream o;
  o << "<table><thead><tr><th>" << esc(key_title)
    << "</th><th>runs</th><th>found</th><th>pass</th><th>collision-free</th><th>errors</th>"
       "<th>length median</th><th>length p95</th><th>planned clearance median</th><th>simulated clearance median</th>"
       "<th>simulated clearance p95</th><th>planning ms median</th><th>planning ms p95</th><th>sim ms median</th>"
    << (moving ? "<th>time to goal median, s</th><th>waiting median, s</th>" : "") << "</tr></thead><tbody>\n";
  for (const json& row : rows) {
    const json& st = row["status"];
    const std::size_t errors = st.value("error", 0) + st.value("timeout", 0) + st.value("crashed", 0);
    o << "<tr><td>" << esc(row.value(key, "")) << "</td><td>" << row["runs"] << "</td><td>"
      << percent(row["success_rate"]) << "</td><td>" << percent(row["pass_rate"]) << "</td><td>"
      << percent(row["collision_free_rate"]) << "</td><td>" << errors << "</td><td>"
      << fmt_json(row["length"]["median"], 4) << "</td><td>" << fmt_json(row["length"]["p95"], 4) << "</td><td>"
      << fmt_json(row["planned_clearance"]["median"]) << "</td><td>" << fmt_json(row["sim_clearance"]["median"])
      << "</td><td>" << fmt_json(row["sim_clearance"]["p95"]) << "</td><td>" << fmt_json(row["plan_ms"]["median"])
      << "</td><td>" << fmt_json(row["plan_ms"]["p95"]) << "</td><td>" << fmt_json(row["sim_ms"]["median"]);
    if (moving) {
      o << "</td><td>" << fmt_json(row["time_to_goal"]["median"], 4) << "</td><td>"
        << fmt_json(row["waiting_time"]["median"], 4);
    }
    o << "</td></tr>\n";
  }
  o << "</tbody></table>\n";
  return o.str();
}
}  // namespace

std::string report_html(const std::vector<RunRecord>& records, const json& summary, const json& manifest) {
  const auto planners = ordered(records, planner_of);
  const auto families = ordered(records, family_of);
  const json& overall = summary["overall"];
  const bool moving = has_moving_runs(records);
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

  o << "<h2>By planner</h2>\n" << aggregate_table("planner", summary["by_planner"], "planner", moving);
  o << "<h2>By scenario family</h2>\n" << aggregate_table("family", summary["by_family"], "family", moving);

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
  if (moving) {
    // Per planner: the time to goal of its runs among moving obstacles, per family.
    std::vector<std::string> moving_families;
    for (const auto& f : families) {
      if (std::any_of(records.begin(), records.end(),
                      [&](const RunRecord& r) { return r.run.family == f && moving_run(r); }))
        moving_families.push_back(f);
    }
    for (const auto& p : planners) {
      std::vector<std::vector<double>> arrival(moving_families.size());
      for (const RunRecord& r : records) {
        if (r.run.planner != p || !moving_run(r)) continue;
        const auto f = static_cast<std::size_t>(
            std::find(moving_families.begin(), moving_families.end(), r.run.family) - moving_families.begin());
        if (auto t = time_to_goal(r)) arrival[f].push_back(*t);
      }
      o << box_plot("Time to goal: " + p, moving_families, arrival, false, "time to goal, s");
    }
  }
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
       "<th>simulated clearance</th><th>contacts</th><th>planning ms</th><th>sim ms</th>"
    << (moving ? "<th>time to goal, s</th><th>waiting, s</th>" : "") << "</tr></thead><tbody>\n";
  for (const RunRecord& r : records) {
    o << "<tr><td>" << r.run.index << "</td><td>" << esc(r.run.scenario) << "</td><td>" << esc(r.run.family)
      << "</td><td>" << esc(r.run.planner) << "</td><td>" << r.run.seed << "</td><td>" << esc(r.status) << "</td><td>"
      << esc(plan_status(r)) << "</td><td class='" << (r.passed() ? "ok" : "bad") << "'>" << esc(r.verdict)
      << "</td><td>" << fmt(length_of(r), 5) << "</td><td>" << fmt(planned_clearance(r)) << "</td><td>"
      << fmt(sim_clearance(r)) << "</td><td>" << esc(contacts_text(r)) << "</td><td>" << fmt(plan_ms(r)) << "</td><td>"
      << fmt(sim_ms(r));
    if (moving) o << "</td><td>" << fmt(time_to_goal(r), 4) << "</td><td>" << fmt(waiting_time(r), 4);
    o << "</td></tr>\n";
  }
  o << "</tbody></table></details>\n";
  o << "<p style='font-size:12px;color:#666'>Medians and 95th percentiles interpolate linearly between closest ranks. "
       "Found: the planner returned a path. Pass: the path was executed in Box2D without contact, within the required "
       "clearance, and reached the goal. Collision-free: share of simulated runs without any contact."
    << (moving ? " Time to goal: when the simulated robot came to stay within the goal tolerances; waiting: the time "
                 "the plan's schedule stands still before the goal (runs among moving obstacles)."
               : "")
    << "</p>\n";
  o << "</body></html>\n";
  return o.str();
}

}  // namespace freeway::harness
