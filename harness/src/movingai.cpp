#include "freeway/harness/movingai.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "freeway/core/scenario.hpp"
#include "freeway/harness/commands.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/grid/grid.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"
#include "harness_detail.hpp"

namespace freeway::harness {

namespace {

using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

}  // namespace

MovingAISummary run_movingai(const MovingAICommand& cmd) {
  if (cmd.method != "grid" && cmd.method != "cso") {
    throw std::invalid_argument("unknown method \"" + cmd.method + "\" (grid or cso)");
  }
  const scenarios::GridMap map = scenarios::read_movingai_map(cmd.map_path);
  std::vector<scenarios::MovingAIQuery> queries = scenarios::read_movingai_scen(cmd.scen_path);
  if (cmd.limit > 0 && queries.size() > cmd.limit) queries.resize(cmd.limit);

  MovingAISummary summary;
  const auto t0 = Clock::now();
  std::optional<planner::OccupancyGrid> grid;
  std::optional<planner::GridGraph> graph;
  std::optional<planner::CsoSpace> space;
  if (cmd.method == "grid") {
    grid.emplace(map.width, map.height, 1.0);
    for (int y = 0; y < map.height; ++y) {
      for (int x = 0; x < map.width; ++x) {
        if (!map.is_passable(x, y)) grid->set_blocked(x, y);
      }
    }
    graph.emplace(*grid);
  } else {
    space.emplace(scenarios::movingai_scenario(map, cmd.map_path), 0.0, 0.0);
  }
  summary.preprocess_ms = us_since(t0) / 1000.0;

  planner::SearchWorkspace workspace;
  std::vector<double> times;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto& q = queries[i];
    MovingAIResult r;
    r.id = i;
    r.sx = q.sx;
    r.sy = q.sy;
    r.gx = q.gx;
    r.gy = q.gy;
    r.expected = q.optimal_length;
    r.tolerance = q.optimal_tolerance;
    const auto tq = Clock::now();
    if (graph) {
      planner::GridPath p =
          planner::find_grid_path(*graph, {q.sx, q.sy}, {q.gx, q.gy}, planner::SearchAlgorithm::astar, workspace);
      r.time_us = us_since(tq);
      r.length = p.cells.empty() ? -1.0 : p.length;
      r.expanded = p.expanded;
    } else {
      planner::CsoQueryResult c =
          space->query({double(q.sx), double(q.sy)}, {double(q.gx), double(q.gy)}, planner::SearchAlgorithm::astar);
      r.time_us = us_since(tq);
      r.length = c.status == PlanStatus::found ? c.length : -1.0;
      r.expanded = c.expanded;
    }
    r.abs_error = r.length < 0 ? INFINITY : std::abs(r.length - r.expected);
    if (graph) {
      // The files store single-precision optima (16room_000 prints 286.764 for
      // 151 + 96 sqrt 2 = 286.76450..., whose float is 286.76449585), so a printed value
      // may also be off by one float step at its magnitude.
      const float f = static_cast<float>(r.expected);
      const double float_step = std::nextafter(f, 1e30f) - f;
      r.match = r.length >= 0 && r.abs_error <= r.tolerance + float_step + 1e-9;
    } else {
      // Any-angle paths between corner points are never longer than the octile optimum.
      r.match = r.length >= 0 && r.length <= r.expected + r.tolerance + 1e-9;
    }
    summary.matches += r.match ? 1 : 0;
    times.push_back(r.time_us);
    summary.results.push_back(r);
  }
  if (!times.empty()) {
    double sum = 0;
    for (double t : times) sum += t;
    summary.mean_us = sum / times.size();
    std::sort(times.begin(), times.end());
    summary.p99_us = times[std::min(times.size() - 1, std::size_t(std::ceil(0.99 * times.size())) - 1)];
  }
  return summary;
}

int movingai(const MovingAICommand& cmd, std::ostream& out, std::ostream& err) {
  MovingAISummary s;
  try {
    s = run_movingai(cmd);
  } catch (const scenarios::InputError& e) {
    for (const auto& issue : e.issues()) err << issue.to_string() << "\n";
    return exit_bad_input;
  } catch (const std::invalid_argument& e) {
    err << "freeway movingai: " << e.what() << "\n";
    return exit_bad_input;
  }
  std::ostringstream csv;
  csv << "id,sx,sy,gx,gy,expected,length,abs_error,time_us,expanded\n" << std::setprecision(12);
  for (const auto& r : s.results) {
    csv << r.id << ',' << r.sx << ',' << r.sy << ',' << r.gx << ',' << r.gy << ',' << r.expected << ',' << r.length
        << ',' << r.abs_error << ',' << std::setprecision(4) << r.time_us << std::setprecision(12) << ',' << r.expanded
        << '\n';
  }
  if (cmd.output.empty()) {
    out << csv.str();
  } else if (!detail::write_file(cmd.output, csv.str(), err)) {
    return exit_bad_input;
  }
  err << std::fixed << std::setprecision(2) << cmd.method << " " << cmd.map_path << ": " << s.results.size()
      << " queries, " << s.matches << " match"
      << (cmd.method == "cso" ? " (<= octile optimum)" : " (within printed precision)") << ", query mean " << s.mean_us
      << " us, p99 " << s.p99_us << " us, preprocessing " << s.preprocess_ms << " ms\n";
  return s.matches == s.results.size() ? exit_ok : exit_negative;
}

}  // namespace freeway::harness
