// Sweeps: the run list, one run, the worker pool, results.jsonl, resume, shards, merge.

#include "freeway/harness/sweep.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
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
#include "freeway/planner/planner.hpp"
#include "freeway/render/frame.hpp"
#include "freeway/render/image.hpp"
#include "freeway/render/renderer.hpp"
#include "freeway/render/video.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "freeway/sim/execute.hpp"
#include "harness_detail.hpp"

#ifdef __has_feature
#if __has_feature(address_sanitizer)
// AddressSanitizer before LLVM 18 takes no locks around fork(): a child forked while another
// thread holds one of its allocator or stack-depot locks deadlocks on its first allocation.
// The sanitizer build (scripts/sanitize) holds them across the fork, as LLVM 18 does itself.
namespace __asan {
void asan_mz_force_lock();
void asan_mz_force_unlock();
}  // namespace __asan
namespace __sanitizer {
void StackDepotLockAll();
void StackDepotUnlockAll();
}  // namespace __sanitizer
#define FREEWAY_SANITIZER_FORK_LOCKS 1
#endif
#endif

namespace freeway::harness {

using json = nlohmann::json;
namespace fs = std::filesystem;
using scenarios::PictureMode;
using scenarios::SweepPlanner;
using scenarios::SweepScenario;
using scenarios::SweepSpec;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

json param_json(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const double* d = std::get_if<double>(&v)) return *d;
  return std::get<std::string>(v);
}

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// The sweep file and its runs

std::vector<std::pair<std::string, std::string>> check_planner_entry(const SweepPlanner& entry) {
  std::vector<std::pair<std::string, std::string>> out;
  const planner::PlannerInfo* info = planner::find_planner(entry.method);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& p : planner::registry()) names.push_back(p.name);
    std::string msg = "unknown method \"" + entry.method + "\"";
    const std::string near = scenarios::nearest_name(entry.method, names);
    if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
    msg += " (registered:";
    for (const auto& n : names) msg += " " + n;
    msg += ")";
    out.emplace_back(entry.pointer + "/method", msg);
    return out;
  }
  for (const auto& [key, value] : entry.options) {
    try {
      planner::resolve_options(*info, {}, {{key, value}});
    } catch (const std::invalid_argument& e) {
      std::string token;
      for (char c : key) token += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
      out.emplace_back(entry.pointer + "/" + token, e.what());
    }
  }
  return out;
}

std::vector<SweepRun> list_runs(const SweepSpec& spec) {
  std::vector<SweepRun> runs;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    for (std::size_t p = 0; p < spec.planners.size(); ++p) {
      for (std::int64_t seed : spec.seeds) {
        for (int r = 0; r < spec.repeats; ++r) {
          SweepRun run;
          run.index = runs.size();
          run.scenario = s;
          run.planner = p;
          run.seed = seed;
          run.repeat = r;
          const json key = {{"scenario", spec.scenarios[s].content},
                            {"planner", spec.planners[p].entry},
                            {"sim", spec.sim_json},
                            {"seed", seed},
                            {"repeat", r}};
          run.id = scenarios::hex64(scenarios::fnv1a64(key.dump()));
          runs.push_back(std::move(run));
        }
      }
    }
  }
  return runs;
}

Sweep load_sweep(const std::string& path) {
  planner::registry();  // built here, before any worker thread or child process exists
  Sweep sw;
  sw.spec = scenarios::load_sweep(path, check_planner_entry);
  sw.runs = list_runs(sw.spec);
  std::map<std::string, std::size_t> ids;
  for (const SweepRun& r : sw.runs) {
    if (auto [it, inserted] = ids.emplace(r.id, r.index); !inserted) {
      throw scenarios::InputError(
          {scenarios::InputIssue{path, "",
                                 "runs " + std::to_string(it->second) + " and " + std::to_string(r.index) +
                                     " are the same run (id " + r.id + ")"}});
    }
  }
  return sw;
}

RunPictures pictures_of(const SweepSpec& spec, const std::string& out_dir) {
  RunPictures p;
  p.out_dir = out_dir;
  p.stills = spec.stills;
  p.video = spec.video;
  p.video_sample = spec.video_sample;
  p.width = spec.width;
  p.height = spec.height;
  p.fps = spec.fps;
  return p;
}

// ---------------------------------------------------------------------------------------
// One run

namespace {

/// The fields every record has, whatever happened to the run.
json base_record(const SweepSpec& spec, const SweepRun& run) {
  const SweepScenario& sc = spec.scenarios[run.scenario];
  const SweepPlanner& pe = spec.planners[run.planner];
  const Scenario& s = sc.scenario;
  json r;
  r["format"] = "freeway/run@1";
  r["index"] = run.index;
  r["id"] = run.id;
  r["scenario"] = s.name;
  r["family"] = sc.family;
  r["origin"] = sc.origin;
  r["planner"] = pe.label;
  r["method"] = pe.method;
  json options = json::object();
  for (const auto& [k, v] : pe.options) options[k] = param_json(v);
  r["options"] = options;
  r["seed"] = run.seed;
  r["repeat"] = run.repeat;
  r["world"] = {{"obstacles", s.obstacles.size()},
                {"obstacle_vertices", sc.obstacle_vertices},
                {"robot_vertices", s.robot.polygon.size()},
                {"robot_radius", s.robot.radius()}};
  r["status"] = "ok";
  r["plan"] = nullptr;
  r["sim"] = nullptr;
  r["verdict"] = "fail";
  r["reasons"] = json::array();
  return r;
}

json failed_record(const SweepSpec& spec, const SweepRun& run, const std::string& status, const std::string& message,
                   double total_ms) {
  json r = base_record(spec, run);
  r["status"] = status;
  r["message"] = message;
  r["reasons"] = json::array({status + ": " + message});
  r["expect"] = {{"checked", false}, {"met", false}, {"failures", json::array()}};
  r["timings"] = {{"plan_ms", nullptr}, {"sim_ms", nullptr}, {"render_ms", 0.0}, {"total_ms", total_ms}};
  return r;
}

/// The scenario's expectations for this method, checked against the record.
json check_expectations(const Scenario& s, const std::string& method, const json& rec) {
  const Expectation& e = s.expect.for_method(method);
  json out = {{"checked", false}, {"met", true}, {"failures", json::array()}};
  if (!e.status && !e.length && !e.min_clearance && !e.verdict) return out;
  out["checked"] = true;
  auto fail = [&](const std::string& why) {
    out["met"] = false;
    out["failures"].push_back(why);
  };
  const json& plan = rec["plan"];
  const std::string status = plan.is_object() ? plan.value("status", "") : rec.value("status", "");
  if (e.status && status != *e.status) fail("status " + status + ", expected " + *e.status);
  if (e.length && plan.is_object() && status == "found") {
    const double length = plan.value("length", 0.0);
    if (std::fabs(length - *e.length) > e.tol) {
      std::ostringstream m;
      m << std::setprecision(10) << "length " << length << ", expected " << *e.length << " +- " << e.tol;
      fail(m.str());
    }
  }
  if (e.min_clearance && plan.is_object() && plan["min_clearance"].is_number()) {
    const double c = plan["min_clearance"].get<double>();
    if (c < *e.min_clearance - 1e-9) {
      std::ostringstream m;
      m << std::setprecision(10) << "planned clearance " << c << ", expected at least " << *e.min_clearance;
      fail(m.str());
    }
  }
  if (e.verdict && rec.value("verdict", "") != *e.verdict) {
    fail("verdict " + rec.value("verdict", "") + ", expected " + *e.verdict);
  }
  return out;
}

bool sampled_for_video(const std::string& id, double fraction) {
  if (!(fraction > 0)) return false;
  const std::uint64_t v = std::stoull(id, nullptr, 16);
  return static_cast<double>(v >> 11) * 0x1.0p-53 < fraction;
}

/// Renderers are used by one thread at a time (runs in worker threads share this lock).
std::mutex& render_mutex() {
  static std::mutex m;
  return m;
}

void render_execution(const Scenario& s, const Plan& plan, const sim::Execution& e, const std::string& label,
                      const RunPictures& pics, const std::string& still, const std::string& video,
                      std::vector<std::string>& problems) {
  VisualOutputs v;
  v.width = pics.width;
  v.height = pics.height;
  std::optional<render::Renderer> renderer;
  try {
    renderer.emplace(detail::render_options(s, v));
  } catch (const std::exception& ex) {
    problems.push_back(std::string("no pictures: ") + ex.what());
    return;
  }
  const render::FrameLayers base = detail::plan_layers(s, plan);
  std::vector<Pose> poses;
  for (const auto& t : e.trajectory) poses.push_back(t.pose);
  if (!still.empty()) {
    render::FrameLayers layers = base;
    layers.clearance_witness = std::make_pair(e.min_clearance_at.robot_point, e.min_clearance_at.obstacle_point);
    layers.clearance = e.min_clearance;
    if (e.first_contact) layers.contacts.push_back(e.first_contact->point);
    layers.overlay_lines = render::overlay_lines({s.name, label, e.sim_time, e.min_clearance, e.verdict});
    try {
      render::write_png(still, renderer->render(render::still_frame(layers, poses)));
    } catch (const std::exception& ex) {
      problems.push_back(std::string("still not written: ") + ex.what());
    }
  }
  if (video.empty() || e.trajectory.empty()) return;
  try {
    render::VideoOptions vo;
    vo.fps = pics.fps;
    render::VideoWriter writer(video, renderer->width(), renderer->height(), vo);
    const auto schedule = render::frame_schedule(e.trajectory.size(), e.dt, pics.fps);
    render::Image image;
    for (const render::FrameSample& fs : schedule) {
      const auto& sample = e.trajectory[fs.sample];
      render::FrameLayers layers = base;
      layers.trail.assign(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(fs.sample) + 1);
      layers.robot_pose = sample.pose;
      layers.clearance_witness = detail::witness_at(s, sample.pose);
      layers.clearance = sample.clearance;
      if (e.first_contact && e.first_contact->t <= fs.time) layers.contacts.push_back(e.first_contact->point);
      const bool last = fs.frame + 1 == schedule.size();
      layers.overlay_lines =
          render::overlay_lines({s.name, label, fs.time, sample.clearance, last ? e.verdict : std::string("running")});
      renderer->render_into(layers, image);
      writer.write(image);
    }
    writer.close();
  } catch (const std::exception& ex) {
    problems.push_back(std::string("video not written: ") + ex.what());
    std::error_code ec;
    fs::remove(video, ec);
  }
}

}  // namespace

json run_one(const SweepSpec& spec, const SweepRun& run, const RunPictures& pics) {
  const auto t0 = Clock::now();
  const SweepScenario& sc = spec.scenarios[run.scenario];
  const SweepPlanner& pe = spec.planners[run.planner];
  const Scenario& s = sc.scenario;
  json rec = base_record(spec, run);

  ParamMap overrides = pe.options;
  if (const planner::PlannerInfo* info = planner::find_planner(pe.method)) {
    for (const auto& p : info->params) {
      if (p.name == "seed" && !overrides.count("seed")) overrides["seed"] = static_cast<double>(run.seed);
    }
  }
  std::optional<Plan> plan;
  std::string error;
  try {
    plan = detail::make_plan(s, pe.method, overrides, false, error);
  } catch (const std::exception& e) {
    plan.reset();
    error = std::string("the planner threw: ") + e.what();
  }
  const double plan_ms = ms_since(t0);
  std::optional<double> sim_ms;
  std::optional<sim::Execution> execution;
  if (!plan) {
    rec["status"] = "error";
    rec["message"] = error;
    rec["reasons"] = json::array({"error: " + error});
  } else {
    rec["plan"] = scenarios::plan_to_json(*plan);
    if (!plan->found()) {
      rec["reasons"] = json::array({"no plan: " + std::string(to_string(plan->status))});
    } else {
      const auto t1 = Clock::now();
      try {
        ParamMap params = s.sim;
        for (const auto& [k, v] : spec.sim) params[k] = v;
        if (!spec.sim.count("disturbance_seed")) params["disturbance_seed"] = static_cast<double>(run.seed);
        const sim::SimOptions options = sim::SimOptions::from_params(params, s);
        execution = sim::execute(s, *plan, options);
        rec["sim"] = detail::execution_json(*execution);
        rec["verdict"] = execution->verdict;
        rec["reasons"] = execution->reasons;
      } catch (const std::exception& e) {
        rec["status"] = "error";
        rec["message"] = std::string("cannot execute: ") + e.what();
        rec["reasons"] = json::array({"error: cannot execute: " + std::string(e.what())});
      }
      sim_ms = ms_since(t1);
    }
  }
  rec["expect"] = check_expectations(s, pe.method, rec);

  // Pictures.
  const auto t2 = Clock::now();
  const bool failed = rec["verdict"] != "pass";
  auto wanted = [&](PictureMode m) { return m == PictureMode::all || (m == PictureMode::failures && failed); };
  const bool want_still = !pics.out_dir.empty() && wanted(pics.stills);
  const bool want_video =
      !pics.out_dir.empty() && execution && (wanted(pics.video) || sampled_for_video(run.id, pics.video_sample));
  if (want_still || want_video) {
    std::lock_guard<std::mutex> lock(render_mutex());
    std::vector<std::string> problems;
    const std::string still_rel = "stills/" + run.id + ".png", video_rel = "videos/" + run.id + ".mp4";
    const std::string still = want_still ? (fs::path(pics.out_dir) / still_rel).string() : "";
    const std::string video = want_video ? (fs::path(pics.out_dir) / video_rel).string() : "";
    std::error_code ec;
    if (want_still) fs::create_directories(fs::path(pics.out_dir) / "stills", ec);
    if (want_video) fs::create_directories(fs::path(pics.out_dir) / "videos", ec);
    // The record's plan has no geometry (it is not part of the result); the pictures
    // show it, from the same deterministic planner asked once more.
    std::optional<Plan> drawn;
    if (plan) {
      std::string ignored;
      try {
        drawn = detail::make_plan(s, pe.method, overrides, true, ignored);
      } catch (const std::exception&) {
        drawn.reset();
      }
      if (!drawn) drawn = plan;
    }
    if (execution) {
      render_execution(s, *drawn, *execution, pe.label, pics, still, video, problems);
    } else if (want_still) {
      Plan shown = drawn ? *drawn : Plan{};
      if (!drawn) {
        shown.scenario = s.name;
        shown.method = pe.method;
      }
      VisualOutputs v;
      v.still = still;
      v.width = pics.width;
      v.height = pics.height;
      std::ostringstream errs;
      if (!render_plan_still(s, shown, v, errs)) problems.push_back(errs.str());
    }
    if (want_still && fs::exists(still, ec)) rec["still"] = still_rel;
    if (want_video && fs::exists(video, ec)) rec["video"] = video_rel;
    if (!problems.empty()) rec["picture_problems"] = problems;
  }
  const double render_ms = ms_since(t2);
  rec["timings"] = {{"plan_ms", plan_ms},
                    {"sim_ms", sim_ms ? json(*sim_ms) : json(nullptr)},
                    {"render_ms", render_ms},
                    {"total_ms", ms_since(t0)}};
  return rec;
}

// ---------------------------------------------------------------------------------------
// results.jsonl

namespace {

std::string results_path(const std::string& dir) {
  return (fs::path(dir) / "results.jsonl").string();
}
std::string manifest_path(const std::string& dir) {
  return (fs::path(dir) / "manifest.json").string();
}

/// Appends whole lines: one write() each (continued only if the kernel takes less),
/// then fsync, under a lock so that lines of different workers never interleave.
class ResultsFile {
 public:
  ResultsFile() = default;
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;
  ~ResultsFile() {
    if (fd_ >= 0) ::close(fd_);
  }

  bool open(const std::string& path, std::string& error) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      error = "cannot open " + path + ": " + std::strerror(errno);
      return false;
    }
    // A run's child process of a sweep that was just killed may hold the file for a
    // moment after its parent is gone: wait a little before giving up.
    for (int attempt = 0; ::flock(fd_, LOCK_EX | LOCK_NB) != 0; ++attempt) {
      if (errno != EWOULDBLOCK || attempt == 50) {
        error = "another sweep is writing to " + path;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return true;
  }
  bool append(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    const char* p = line.data();
    std::size_t left = line.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    return ::fsync(fd_) == 0;
  }

 private:
  int fd_ = -1;
  std::mutex mutex_;
};

/// Cuts a torn last line (no newline) off the file; returns the bytes dropped.
std::size_t drop_torn_line(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size == 0) return 0;
  const std::string text = scenarios::read_text_file(path);
  if (text.back() == '\n') return 0;
  const auto last = text.rfind('\n');
  const std::size_t keep = last == std::string::npos ? 0 : last + 1;
  if (::truncate(path.c_str(), static_cast<off_t>(keep)) != 0) return 0;
  return text.size() - keep;
}

/// Every complete, parseable record line of a results file, in file order.
std::vector<json> parse_results(const std::string& path, std::ostream& err) {
  std::vector<json> out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  std::string text;
  try {
    text = scenarios::read_text_file(path);
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return out;
  }
  std::size_t start = 0, line_no = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    ++line_no;
    if (end == std::string::npos) {
      err << path << ":" << line_no << ": torn last line (no newline) ignored\n";
      break;
    }
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("id") || !j["id"].is_string() || !j.contains("index") ||
        !j["index"].is_number_unsigned()) {
      err << path << ":" << line_no << ": not a run record; skipped\n";
      continue;
    }
    out.push_back(std::move(j));
  }
  return out;
}

std::vector<json> unique_sorted(std::vector<json> records) {
  std::set<std::string> seen;
  std::vector<json> out;
  for (json& r : records) {
    if (seen.insert(r["id"].get<std::string>()).second) out.push_back(std::move(r));
  }
  std::stable_sort(out.begin(), out.end(), [](const json& a, const json& b) {
    const auto ia = a["index"].get<std::size_t>(), ib = b["index"].get<std::size_t>();
    if (ia != ib) return ia < ib;
    return a["id"].get<std::string>() < b["id"].get<std::string>();
  });
  return out;
}

json read_manifest(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(manifest_path(dir), ec)) return json::object();
  try {
    json j = json::parse(scenarios::read_text_file(manifest_path(dir)));
    return j.is_object() ? j : json::object();
  } catch (const std::exception&) {
    return json::object();
  }
}

}  // namespace

std::vector<json> read_results(const std::string& dir, std::ostream& err) {
  return unique_sorted(parse_results(results_path(dir), err));
}

json strip_timings(json record) {
  record.erase("timings");
  if (record.contains("plan") && record["plan"].is_object() && record["plan"].contains("stats")) {
    record["plan"]["stats"].erase("preprocess_ms");
    record["plan"]["stats"].erase("query_ms");
  }
  return record;
}

std::optional<std::pair<int, int>> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  try {
    std::size_t a = 0, b = 0;
    const int k = std::stoi(text.substr(0, slash), &a);
    const int n = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) return std::nullopt;
    if (n < 1 || k < 1 || k > n) return std::nullopt;
    return std::make_pair(k, n);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// ---------------------------------------------------------------------------------------
// Running one run in a child process

namespace {

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : std::string());
}

/// fork(), with the sanitizer runtime's locks held across it in the sanitizer build.
pid_t fork_process() {
#ifdef FREEWAY_SANITIZER_FORK_LOCKS
  __asan::asan_mz_force_lock();
  __sanitizer::StackDepotLockAll();
  const pid_t pid = ::fork();
  __sanitizer::StackDepotUnlockAll();
  __asan::asan_mz_force_unlock();
  return pid;
#else
  return ::fork();
#endif
}

/// Runs `run` in a forked child that sends its record back through a pipe. A child that
/// does not answer within `timeout` seconds is killed; one that dies is recorded as
/// crashed. Falls back to running in this thread when no process can be made.
json run_isolated(const SweepSpec& spec, const SweepRun& run, const RunPictures& pics, std::optional<double> timeout) {
  const auto t0 = Clock::now();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return run_one(spec, run, pics);
  const pid_t pid = fork_process();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return run_one(spec, run, pics);
  }
  if (pid == 0) {
    // Keep only the standard streams and this run's pipe: the results file (and its
    // lock) stays with the sweep, and the pipes of runs that other workers started at
    // the same time must not stay open here, or their readers would wait for this run.
    const unsigned keep = static_cast<unsigned>(fds[1]);
    if (keep > 3) ::close_range(3, keep - 1, 0);
    ::close_range(keep + 1, ~0u, 0);
    ::signal(SIGPIPE, SIG_DFL);
    std::string text = run_one(spec, run, pics).dump();
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
      const ssize_t n = ::write(fds[1], p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        ::_exit(3);
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string text;
  bool timed_out = false;
  char buf[1 << 16];
  while (true) {
    int wait_ms = -1;
    if (timeout) {
      const double left = *timeout * 1000.0 - ms_since(t0);
      if (left <= 0) {
        timed_out = true;
        break;
      }
      wait_ms = static_cast<int>(std::ceil(std::min(left, 1e9)));
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int r = ::poll(&pfd, 1, wait_ms);
    if (r < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (r == 0) continue;  // the deadline check above ends the wait
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const double total = ms_since(t0);
  if (timed_out) {
    std::ostringstream m;
    m << "no result within " << *timeout << " s; the run was stopped";
    return failed_record(spec, run, "timeout", m.str(), total);
  }
  if (WIFSIGNALED(status)) {
    return failed_record(spec, run, "crashed", "the run's process was killed by " + signal_text(WTERMSIG(status)),
                         total);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return failed_record(spec, run, "crashed",
                         "the run's process exited with code " + std::to_string(WEXITSTATUS(status)), total);
  }
  json rec = json::parse(text, nullptr, false);
  if (rec.is_discarded() || !rec.is_object()) {
    return failed_record(spec, run, "crashed", "the run's process sent no record", total);
  }
  return rec;
}

// ---------------------------------------------------------------------------------------
// Progress

struct Counts {
  std::size_t done = 0, pass = 0, fail = 0, errors = 0;
};

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  std::ostringstream o;
  if (s >= 3600) {
    o << s / 3600 << ":" << std::setw(2) << std::setfill('0') << (s / 60) % 60 << ":" << std::setw(2) << s % 60;
  } else {
    o << s / 60 << ":" << std::setw(2) << std::setfill('0') << s % 60;
  }
  return o.str();
}

class Progress {
 public:
  Progress(std::ostream& err, SweepCommand::Progress mode, std::size_t total, std::size_t already)
      : err_(err),
        total_(total),
        already_(already),
        start_(Clock::now()),
        last_line_(start_),
        next_line_at_(already + std::max<std::size_t>(1, (total + 9) / 10)) {
    if (mode == SweepCommand::Progress::automatic) {
      mode =
          (&err == &std::cerr && ::isatty(STDERR_FILENO)) ? SweepCommand::Progress::bar : SweepCommand::Progress::lines;
    }
    mode_ = mode;
  }

  /// Called from the main thread now and then, and once at the end.
  void show(const Counts& c, bool final) {
    if (mode_ == SweepCommand::Progress::none) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const std::size_t todo = total_ - already_;
    const double rate = elapsed > 0 ? c.done / elapsed : 0.0;
    const double eta = c.done > 0 ? (todo - c.done) / rate : NAN;
    const std::size_t finished = already_ + c.done;
    std::ostringstream counts;
    counts << "pass " << c.pass << "  fail " << c.fail << "  error " << c.errors;
    if (mode_ == SweepCommand::Progress::bar) {
      if (!final && std::chrono::duration<double>(Clock::now() - last_line_).count() < 0.1) return;
      last_line_ = Clock::now();
      constexpr int width = 28;
      const int filled = total_ ? static_cast<int>(width * finished / total_) : width;
      err_ << "\r[" << std::string(filled, '#') << std::string(width - filled, '-') << "] " << finished << "/" << total_
           << "  " << counts.str() << "  " << std::fixed << std::setprecision(1) << rate << " runs/s  "
           << (final ? "done in " + duration_text(elapsed) : "ETA " + duration_text(eta)) << "\x1b[K";
      err_.unsetf(std::ios::floatfield);
      if (final) err_ << "\n";
      err_.flush();
      return;
    }
    const double since = std::chrono::duration<double>(Clock::now() - last_line_).count();
    const std::size_t step = std::max<std::size_t>(1, (total_ + 9) / 10);
    if (!final && since < 5.0 && finished < next_line_at_) return;
    if (!final && finished == total_) return;  // the final line says it
    last_line_ = Clock::now();
    next_line_at_ = (finished / step + 1) * step;
    err_ << "sweep: " << finished << "/" << total_ << " runs (" << (total_ ? 100 * finished / total_ : 100)
         << "%): " << c.pass << " pass, " << c.fail << " fail, " << c.errors << " errors; " << std::fixed
         << std::setprecision(1) << rate << " runs/s, "
         << (final ? "done in " + duration_text(elapsed) : "ETA " + duration_text(eta)) << "\n";
    err_.unsetf(std::ios::floatfield);
  }

 private:
  std::ostream& err_;
  SweepCommand::Progress mode_ = SweepCommand::Progress::lines;
  std::size_t total_, already_;
  Clock::time_point start_, last_line_;
  std::size_t next_line_at_ = 0;
};

void count(Counts& c, const json& rec) {
  ++c.done;
  if (rec.value("status", "") != "ok") {
    ++c.errors;
  } else if (rec.value("verdict", "") == "pass") {
    ++c.pass;
  } else {
    ++c.fail;
  }
}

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
  m["started"] = previous.contains("started") ? previous["started"] : json(iso_now());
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
    if (const std::size_t dropped = drop_torn_line(results)) {
      err << "freeway sweep: dropped a torn last line (" << dropped << " bytes) from " << results << "\n";
    }
    for (const json& r : parse_results(results, err)) finished.insert(r["id"].get<std::string>());
  }
  ResultsFile file;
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
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) break;
      const SweepRun& run = *pending[k];
      json rec;
      if (cmd.isolate) {
        rec = run_isolated(sw.spec, run, pics, timeout);
      } else {
        const auto t0 = Clock::now();
        rec = run_one(sw.spec, run, pics);
        if (timeout && ms_since(t0) > *timeout * 1000.0) {
          std::ostringstream m;
          m << "the run took " << ms_since(t0) / 1000.0 << " s, over the timeout of " << *timeout
            << " s (in-process runs cannot be stopped; the result was discarded)";
          rec = failed_record(sw.spec, run, "timeout", m.str(), ms_since(t0));
        }
      }
      const bool ok = file.append(rec.dump() + "\n");
      std::lock_guard<std::mutex> lock(mutex);
      if (!ok) write_failed = true;
      count(counts, rec);
      changed.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    changed.notify_all();
  };

  Progress progress(err, cmd.progress, selected.size(), selected.size() - pending.size());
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

  std::vector<json> records = read_results(cmd.out_dir, err);
  if (cmd.reports && !write_reports(cmd.out_dir, records, manifest, err)) return exit_bad_input;

  std::size_t pass = 0, fail = 0, errors = 0;
  for (const json& r : records) {
    if (!selected_ids.count(r["id"].get<std::string>())) continue;
    if (r.value("status", "") != "ok")
      ++errors;
    else if (r.value("verdict", "") == "pass")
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
  std::vector<json> all;
  std::vector<std::pair<std::string, std::size_t>> origin;  // record -> its folder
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
    for (json& r : parse_results(results_path(d), err)) {
      r["__from"] = d;
      all.push_back(std::move(r));
    }
  }
  std::vector<json> records = unique_sorted(std::move(all));
  fs::create_directories(out_dir, ec);
  if (ec) {
    err << "freeway merge: cannot create " << out_dir << ": " << ec.message() << "\n";
    return exit_bad_input;
  }
  std::string text;
  for (json& r : records) {
    const std::string from = r["__from"].get<std::string>();
    r.erase("__from");
    for (const char* key : {"still", "video"}) {
      if (!r.contains(key) || !r[key].is_string()) continue;
      const fs::path src = fs::path(from) / r[key].get<std::string>();
      const fs::path dst = fs::path(out_dir) / r[key].get<std::string>();
      if (fs::exists(src, ec) && !fs::equivalent(src, dst, ec)) {
        fs::create_directories(dst.parent_path(), ec);
        fs::copy_file(src, dst, fs::copy_options::overwrite_existing, ec);
        if (ec) err << "freeway merge: cannot copy " << src.string() << ": " << ec.message() << "\n";
      }
    }
    text += r.dump() + "\n";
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
