// `freeway sweep` (the run list of the shard, resume, the worker pool, the manifest and
// the reports) and `freeway merge`.

#include "freeway/harness/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "freeway/core/distance.hpp"
#include "freeway/harness/commands.hpp"
#include "freeway/harness/report.hpp"
#include "harness_detail.hpp"
#include "sweep_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
namespace fs = std::filesystem;
using detail::Clock;
using detail::Counts;
using detail::manifest_path;
using detail::ms_since;
using detail::parse_results;
using detail::read_manifest;
using detail::results_path;
using scenarios::SweepSpec;

namespace detail {

// Large worlds and long routes cost most: started first, a long run is not the last one
// going on a single worker while the others wait; a world's runs kept together let each
// worker's planners reuse that world's preprocessing. Records do not depend on the order.
void order_for_workers(const scenarios::SweepSpec& spec, std::vector<const SweepRun*>& runs) {
  const std::size_t n = spec.scenarios.size();
  std::vector<std::size_t> world(n);
  for (std::size_t i = 0; i < n; ++i) {
    world[i] = i;
    const Scenario& a = spec.scenarios[i].scenario;
    for (std::size_t j = 0; j < i; ++j) {
      if (world[j] != j || spec.scenarios[j].obstacle_vertices != spec.scenarios[i].obstacle_vertices) continue;
      const Scenario& b = spec.scenarios[j].scenario;
      if (!(a.bounds == b.bounds) || a.obstacles.size() != b.obstacles.size()) continue;
      bool same = true;
      for (std::size_t k = 0; k < a.obstacles.size() && same; ++k) {
        same = a.obstacles[k].polygon == b.obstacles[k].polygon;
      }
      if (same) {
        world[i] = j;
        break;
      }
    }
  }
  std::vector<double> estimate(n), world_total(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Scenario& s = spec.scenarios[i].scenario;
    estimate[i] = static_cast<double>(spec.scenarios[i].obstacle_vertices + 1) *
                  (distance(s.start.position(), s.goal.position()) + 1.0);
  }
  for (const SweepRun* r : runs) world_total[world[r->scenario]] += estimate[r->scenario];
  std::stable_sort(runs.begin(), runs.end(), [&](const SweepRun* a, const SweepRun* b) {
    const std::size_t wa = world[a->scenario], wb = world[b->scenario];
    if (wa != wb) return world_total[wa] != world_total[wb] ? world_total[wa] > world_total[wb] : wa < wb;
    return estimate[a->scenario] > estimate[b->scenario];
  });
}

}  // namespace detail

namespace {

json make_manifest(const Sweep& sw, const SweepCommand& cmd, std::size_t selected, const json& previous,
                   std::optional<double> timeout) {
  const SweepSpec& spec = sw.spec;
  json m;
  m["format"] = "freeway/sweep-manifest@1";
  m["name"] = spec.name;
  m["description"] = spec.description;
  m["sweep"] = cmd.sweep_path;
  m["version"] = cmd.version;
  m["runs"] = sw.runs.size();
  m["shard"] = std::to_string(cmd.shard_index) + "/" + std::to_string(cmd.shard_count);
  m["selected"] = selected;
  m["started"] = previous.contains("started") ? previous["started"] : json(detail::iso_now());
  m["timeout"] = timeout ? json(*timeout) : json(nullptr);
  m["video"] = scenarios::to_string(spec.video);
  m["stills"] = scenarios::to_string(spec.stills);
  m["seeds"] = spec.seeds;
  m["repeats"] = spec.repeats;
  json planners = json::array();
  for (const auto& p : spec.planners)
    planners.push_back({{"label", p.label}, {"method", p.method}, {"entry", p.entry}});
  m["planners"] = planners;
  json scenarios_list = json::array();
  for (const auto& s : spec.scenarios) {
    scenarios_list.push_back({{"name", s.scenario.name},
                              {"family", s.family},
                              {"origin", s.origin},
                              {"obstacles", s.scenario.obstacles.size()},
                              {"obstacle_vertices", s.obstacle_vertices}});
  }
  m["scenarios"] = scenarios_list;
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// freeway sweep

int sweep(const SweepCommand& cmd, std::ostream& out, std::ostream& err) {
  Sweep sw;
  try {
    sw = load_sweep(cmd.sweep_path);
  } catch (const scenarios::InputError& e) {
    for (const auto& issue : e.issues()) err << issue.to_string() << "\n";
    return exit_bad_input;
  }
  if (cmd.shard_count < 1 || cmd.shard_index < 1 || cmd.shard_index > cmd.shard_count) {
    err << "freeway sweep: --shard K/N needs 1 <= K <= N\n";
    return exit_bad_input;
  }
  if (cmd.out_dir.empty()) {
    err << "freeway sweep: --out DIR is required\n";
    return exit_bad_input;
  }
  if (cmd.timeout && !(*cmd.timeout > 0)) {
    err << "freeway sweep: --timeout must be > 0\n";
    return exit_bad_input;
  }
  const std::optional<double> timeout = cmd.timeout ? cmd.timeout : sw.spec.timeout;
  std::error_code ec;
  fs::create_directories(cmd.out_dir, ec);
  if (ec) {
    err << "freeway sweep: cannot create " << cmd.out_dir << ": " << ec.message() << "\n";
    return exit_bad_input;
  }
  const std::string results = results_path(cmd.out_dir);
  std::set<std::string> finished;
  if (fs::exists(results, ec) && fs::file_size(results, ec) > 0) {
    if (!cmd.resume) {
      err << "freeway sweep: " << results << " already holds results; pass --resume to continue that sweep, or "
          << "choose another --out\n";
      return exit_bad_input;
    }
    if (const std::size_t dropped = detail::drop_torn_line(results)) {
      err << "freeway sweep: dropped a torn last line (" << dropped << " bytes) from " << results << "\n";
    }
    for (const RunRecord& r : parse_results(results, err)) finished.insert(r.run.id);
  }
  detail::ResultsFile file;
  std::string error;
  if (!file.open(results, error)) {
    err << "freeway sweep: " << error << "\n";
    return exit_bad_input;
  }

  std::vector<const SweepRun*> selected, pending;
  std::set<std::string> selected_ids;
  for (const SweepRun& r : sw.runs) {
    if (static_cast<int>(r.index % static_cast<std::size_t>(cmd.shard_count)) != cmd.shard_index - 1) continue;
    selected.push_back(&r);
    selected_ids.insert(r.id);
    if (!finished.count(r.id)) pending.push_back(&r);
  }
  std::size_t stale = 0;
  for (const std::string& id : finished) stale += selected_ids.count(id) ? 0 : 1;
  if (stale > 0) {
    err << "freeway sweep: " << results << " holds " << stale << " runs that are not in this sweep (or shard); they "
        << "stay in the file and the reports\n";
  }
  const json manifest = make_manifest(sw, cmd, selected.size(), read_manifest(cmd.out_dir), timeout);
  if (!detail::write_file(manifest_path(cmd.out_dir), manifest.dump(2) + "\n", err)) return exit_bad_input;

  detail::order_for_workers(sw.spec, pending);
  const RunPictures pics = pictures_of(sw.spec, cmd.out_dir);
  unsigned jobs = cmd.jobs > 0 ? cmd.jobs : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, pending.size())));

  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable changed;
  Counts counts;
  std::size_t running = jobs;
  bool write_failed = false;
  auto worker = [&] {
    detail::IsolatedWorker child;
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) break;
      const SweepRun& run = *pending[k];
      RunRecord rec;
      if (cmd.isolate) {
        rec = child.run(sw.spec, run, pics, timeout);
      } else {
        const auto t0 = Clock::now();
        rec = run_one(sw.spec, run, pics);
        if (timeout && ms_since(t0) > *timeout * 1000.0) {
          std::ostringstream m;
          m << "the run took " << ms_since(t0) / 1000.0 << " s, over the timeout of " << *timeout
            << " s (in-process runs cannot be stopped; the result was discarded)";
          rec = detail::failed_record(sw.spec, run, "timeout", m.str(), ms_since(t0));
        }
      }
      const bool ok = file.append(rec);
      std::lock_guard<std::mutex> lock(mutex);
      if (!ok) write_failed = true;
      detail::count(counts, rec);
      changed.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    changed.notify_all();
  };

  detail::Progress progress(err, cmd.progress, selected.size(), selected.size() - pending.size());
  const auto t0 = Clock::now();
  std::vector<std::thread> threads;
  for (unsigned i = 0; i < jobs && !pending.empty(); ++i) threads.emplace_back(worker);
  if (pending.empty()) running = 0;
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (running > 0) {
      changed.wait_for(lock, std::chrono::milliseconds(200));
      progress.show(counts, false);
    }
  }
  for (auto& t : threads) t.join();
  progress.show(counts, true);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (write_failed) {
    err << "freeway sweep: could not append every result to " << results << "\n";
    return exit_bad_input;
  }

  std::vector<RunRecord> records = read_results(cmd.out_dir, err);
  if (cmd.reports && !write_reports(cmd.out_dir, records, manifest, err)) return exit_bad_input;

  std::size_t pass = 0, fail = 0, errors = 0;
  for (const RunRecord& r : records) {
    if (!selected_ids.count(r.run.id)) continue;
    if (!r.ok())
      ++errors;
    else if (r.verdict == "pass")
      ++pass;
    else
      ++fail;
  }
  out << "sweep " << sw.spec.name << ": " << selected.size() << " runs";
  if (cmd.shard_count > 1)
    out << " (shard " << cmd.shard_index << "/" << cmd.shard_count << " of " << sw.runs.size() << ")";
  out << ", " << counts.done << " run now in " << std::fixed << std::setprecision(1) << seconds << " s";
  out.unsetf(std::ios::floatfield);
  out << ": " << pass << " pass, " << fail << " fail, " << errors << " errors or timeouts; results in " << results
      << (cmd.reports ? ", reports in " + cmd.out_dir : std::string()) << "\n";
  return errors > 0 ? exit_negative : exit_ok;
}

// ---------------------------------------------------------------------------------------
// freeway merge

int merge(const std::vector<std::string>& dirs, const std::string& out_dir, std::ostream& out, std::ostream& err) {
  if (dirs.empty() || out_dir.empty()) {
    err << "freeway merge: give the shard folders and --out DIR\n";
    return exit_bad_input;
  }
  std::vector<RunRecord> all;
  std::map<std::string, std::string> from;  // id -> the folder of its first record
  json manifest = json::object();
  std::error_code ec;
  for (const std::string& d : dirs) {
    if (!fs::exists(results_path(d), ec)) {
      err << "freeway merge: " << d << " holds no results.jsonl\n";
      return exit_bad_input;
    }
    const json m = read_manifest(d);
    if (manifest.empty()) {
      manifest = m;
    } else if (!m.empty() &&
               (m.value("name", "") != manifest.value("name", "") || m.value("runs", 0) != manifest.value("runs", 0))) {
      err << "freeway merge: " << d << " holds sweep \"" << m.value("name", "") << "\" with " << m.value("runs", 0)
          << " runs, not \"" << manifest.value("name", "") << "\" with " << manifest.value("runs", 0)
          << "; merging anyway\n";
    }
    for (RunRecord& r : parse_results(results_path(d), err)) {
      from.emplace(r.run.id, d);
      all.push_back(std::move(r));
    }
  }
  std::vector<RunRecord> records = detail::unique_sorted(std::move(all));
  fs::create_directories(out_dir, ec);
  if (ec) {
    err << "freeway merge: cannot create " << out_dir << ": " << ec.message() << "\n";
    return exit_bad_input;
  }
  std::string text;
  for (const RunRecord& r : records) {
    for (const std::optional<std::string>* picture : {&r.pictures.still, &r.pictures.video}) {
      if (!*picture) continue;
      const fs::path src = fs::path(from.at(r.run.id)) / **picture;
      const fs::path dst = fs::path(out_dir) / **picture;
      if (fs::exists(src, ec) && !fs::equivalent(src, dst, ec)) {
        fs::create_directories(dst.parent_path(), ec);
        fs::copy_file(src, dst, fs::copy_options::overwrite_existing, ec);
        if (ec) err << "freeway merge: cannot copy " << src.string() << ": " << ec.message() << "\n";
      }
    }
    text += json(r).dump() + "\n";
  }
  if (!detail::write_file(results_path(out_dir), text, err)) return exit_bad_input;
  if (manifest.empty()) manifest = {{"format", "freeway/sweep-manifest@1"}};
  manifest["shard"] = "merged";
  manifest["merged_from"] = dirs;
  manifest["selected"] = records.size();
  if (!detail::write_file(manifest_path(out_dir), manifest.dump(2) + "\n", err)) return exit_bad_input;
  if (!write_reports(out_dir, records, manifest, err)) return exit_bad_input;
  out << "merged " << dirs.size() << " folders: " << records.size() << " runs";
  if (manifest.contains("runs")) out << " of " << manifest["runs"];
  out << " in " << results_path(out_dir) << ", reports in " << out_dir << "\n";
  return exit_ok;
}

}  // namespace freeway::harness
