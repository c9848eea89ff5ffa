// `freeway serve`: the HTTP server (cpp-httplib) of the interactive page and its JSON API.
// The answers are the harness's own: the plan JSON of `freeway plan` (plan_text), the run
// JSON of `freeway run` (execute_run, run_text), the loader's issues, `freeway methods`'s
// table (methods_json) and the sweep folders' records (read_results). docs/serve.md.
#include "freeway/harness/serve.hpp"

#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "external.hpp"
#include "freeway/harness/commands.hpp"
#include "freeway/harness/run_record.hpp"
#include "freeway/harness/sweep.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"
#include "harness_detail.hpp"
#include "serve_detail.hpp"

namespace freeway::harness {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// Planner methods the API refuses: `exec` runs a program named in the request.
bool refused_method(const std::string& method) {
  return method == "exec";
}

/// A request that cannot be answered as asked: the HTTP status and the JSON body.
struct Refusal {
  int status = 400;
  json body;
};

Refusal refusal(int status, const std::string& reason, json extra = json::object()) {
  extra["error"] = reason;
  return {status, std::move(extra)};
}

void answer(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(2) + "\n", "application/json");
}

void answer(httplib::Response& res, const Refusal& r) {
  answer(res, r.status, r.body);
}

json issues_json(const std::vector<scenarios::InputIssue>& issues, const std::string& prefix) {
  json out = json::array();
  for (const auto& i : issues) {
    json j = {{"pointer", i.pointer.empty() && prefix.empty() ? "" : prefix + i.pointer}, {"reason", i.message}};
    if (i.line) j["line"] = i.line;
    if (i.column) j["column"] = i.column;
    out.push_back(std::move(j));
  }
  return out;
}

/// The request body as JSON; a Refusal (400 with the line and column) when it is not.
json body_json(const httplib::Request& req) {
  try {
    return scenarios::parse_json(req.body, "request body");
  } catch (const scenarios::InputError& e) {
    const auto& i = e.issues().front();
    json extra = json::object();
    if (i.line) extra["line"] = i.line;
    if (i.column) extra["column"] = i.column;
    throw refusal(400, "malformed JSON: " + i.message, extra);
  }
}

/// A scenario in a request may not name a file for the server to read (`map`): the server
/// reads only the files and folders it was given.
void refuse_map(const json& doc, const std::string& prefix) {
  if (doc.is_object() && doc.contains("map")) {
    throw refusal(400, "a scenario sent to the server cannot name a map file; give the file to freeway serve instead",
                  {{"pointer", prefix + "/map"}});
  }
}

/// Reads a scenario given as JSON; the loader's issues, their pointers under `prefix`
/// ("/scenario" in a plan request), are a 400.
Scenario scenario_of(const json& doc, const std::string& prefix) {
  if (!doc.is_object()) throw refusal(400, "the scenario must be a JSON object", {{"pointer", prefix}});
  refuse_map(doc, prefix);
  try {
    return scenarios::parse_scenario(doc.dump(), "request", "");
  } catch (const scenarios::InputError& e) {
    throw refusal(400, "invalid scenario", {{"issues", issues_json(e.issues(), prefix)}});
  }
}

/// The method and planner overrides of a request's "options" object.
struct PlanRequest {
  Scenario scenario;
  std::optional<std::string> method;
  ParamMap overrides;
};

PlanRequest plan_request(const json& body, double time_cap) {
  if (!body.is_object()) throw refusal(400, "the body must be an object {\"scenario\": {...}, \"options\": {...}}");
  for (const auto& [key, value] : body.items()) {
    if (key != "scenario" && key != "options") {
      throw refusal(400, "unknown key \"" + key + "\"; expected scenario and options", {{"pointer", "/" + key}});
    }
  }
  if (!body.contains("scenario")) throw refusal(400, "the body has no scenario", {{"pointer", "/scenario"}});
  PlanRequest r;
  r.scenario = scenario_of(body["scenario"], "/scenario");
  const json options = body.value("options", json::object());
  if (!options.is_object()) throw refusal(400, "options must be an object", {{"pointer", "/options"}});
  for (const auto& [key, value] : options.items()) {
    const std::string pointer = "/options/" + key;
    if (key == "method") {
      if (!value.is_string()) throw refusal(400, "method must be a string", {{"pointer", pointer}});
      r.method = value.get<std::string>();
      continue;
    }
    if (value.is_boolean()) {
      r.overrides[key] = value.get<bool>();
    } else if (value.is_number()) {
      r.overrides[key] = value.get<double>();
    } else if (value.is_string()) {
      r.overrides[key] = value.get<std::string>();
    } else {
      throw refusal(400, "expected a boolean, a number or a string", {{"pointer", pointer}});
    }
  }
  detail::register_planners();
  const std::string method = r.method ? *r.method : param_string(r.scenario.planner, "method", std::string("cso"));
  if (refused_method(method)) {
    throw refusal(400, "method " + method + " runs a program and is not served", {{"pointer", "/options/method"}});
  }
  const planner::PlannerInfo* info = planner::find_planner(method);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& p : planner::registry()) names.push_back(p.name);
    std::string reason = "unknown method \"" + method + "\"";
    const std::string near = scenarios::nearest_name(method, names);
    if (!near.empty()) reason += "; did you mean \"" + near + "\"?";
    throw refusal(400, reason, {{"pointer", "/options/method"}});
  }
  try {
    const ParamMap resolved = planner::resolve_options(*info, r.scenario.planner, r.overrides);
    // The server's time limit: a request that sets none, or a longer one, gets the cap.
    const double limit = param_number(resolved, "time_limit", 0.0);
    if (limit <= 0.0 || limit > time_cap) r.overrides["time_limit"] = time_cap;
  } catch (const std::invalid_argument& e) {
    throw refusal(400, e.what(), {{"pointer", "/options"}});
  }
  return r;
}

/// At most `n` plan, run and picture jobs at once; the others are refused (503), not queued.
class JobSlots {
 public:
  explicit JobSlots(unsigned n) : free_(n) {}
  class Slot {
   public:
    explicit Slot(JobSlots& s) : slots_(s) {
      std::lock_guard lock(slots_.mutex_);
      if (slots_.free_ == 0) throw refusal(503, "busy: every job slot is taken; try again");
      --slots_.free_;
    }
    ~Slot() {
      std::lock_guard lock(slots_.mutex_);
      ++slots_.free_;
    }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;

   private:
    JobSlots& slots_;
  };

 private:
  std::mutex mutex_;
  unsigned free_;
};

/// The last runs, kept for their still and video (rendered when first asked for).
struct KeptRun {
  Scenario scenario;
  Plan plan;
  sim::Execution execution;
  std::map<std::string, std::string> pictures;  ///< "still.png" / "video.mp4" -> bytes
};

class RunStore {
 public:
  static constexpr std::size_t kKept = 8;
  std::string add(std::shared_ptr<KeptRun> run) {
    std::lock_guard lock(mutex_);
    const std::string id = std::string("r") + std::to_string(++counter_);
    runs_.emplace_back(id, std::move(run));
    if (runs_.size() > kKept) runs_.pop_front();
    return id;
  }
  std::shared_ptr<KeptRun> find(const std::string& id) {
    std::lock_guard lock(mutex_);
    for (const auto& [key, run] : runs_) {
      if (key == id) return run;
    }
    return nullptr;
  }

 private:
  std::mutex mutex_;
  std::deque<std::pair<std::string, std::shared_ptr<KeptRun>>> runs_;
  std::size_t counter_ = 0;
};

struct ServedScenario {
  std::string id;      ///< "bundled/maze", "file/0"
  std::string source;  ///< "bundled" or the path as given
  std::string text;    ///< the file's content
};

struct ServedSweep {
  std::string name;
  fs::path root;  ///< canonical
};

/// A sweep record's scenario, rebuilt from its origin: the scenario file (loaded and
/// validated, so only a scenario is ever sent) or the generator, parameters and seed.
json origin_scenario(const std::string& origin, const fs::path& sweep_root) {
  static const std::string kGenerator = "generator ";
  if (origin.rfind(kGenerator, 0) == 0) {
    const std::size_t name_end = origin.find(' ', kGenerator.size());
    const std::size_t seed_at = origin.rfind(" seed ");
    if (name_end == std::string::npos || seed_at == std::string::npos || seed_at < name_end) {
      throw std::invalid_argument("cannot read the origin \"" + origin + "\"");
    }
    const std::string name = origin.substr(kGenerator.size(), name_end - kGenerator.size());
    const json params = json::parse(origin.substr(name_end + 1, seed_at - name_end - 1));
    ParamMap p;
    for (const auto& [k, v] : params.items()) {
      if (v.is_boolean())
        p[k] = v.get<bool>();
      else if (v.is_number())
        p[k] = v.get<double>();
      else
        p[k] = v.get<std::string>();
    }
    const std::uint64_t seed = std::stoull(origin.substr(seed_at + 6));
    return scenarios::generate(name, p, seed, sweep_root.string()).document;
  }
  // A relative origin is relative to where the sweep ran: this folder, else the sweep's.
  fs::path file(origin);
  std::error_code ec;
  if (file.is_relative() && !fs::exists(file, ec)) file = sweep_root / file;
  return scenarios::scenario_to_json(scenarios::load_scenario(file.string()));
}

std::string url_host(const std::string& host) {
  return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

bool loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

class Server {
 public:
  Server(const ServeCommand& cmd, std::vector<ServedScenario> scenarios, std::vector<ServedSweep> sweeps)
      : cmd_(cmd), scenarios_(std::move(scenarios)), sweeps_(std::move(sweeps)), slots_(cmd.jobs) {}

  int run(std::ostream& out, std::ostream& err);

 private:
  void routes();
  bool host_allowed(const httplib::Request& req) const;
  json scenario_list() const;
  void scenario(const std::string& id, httplib::Response& res) const;
  void validate(const httplib::Request& req, httplib::Response& res) const;
  void plan(const httplib::Request& req, httplib::Response& res);
  void run_request(const httplib::Request& req, httplib::Response& res);
  void picture(const std::string& id, const std::string& file, httplib::Response& res);
  const ServedSweep& sweep(const std::string& name) const;
  void sweep_results(const std::string& name, httplib::Response& res) const;
  void sweep_run(const std::string& name, const std::string& id, httplib::Response& res) const;
  void sweep_file(const httplib::Request& req, httplib::Response& res) const;

  /// Runs `handler`, turning a Refusal into its answer and any exception into a 500.
  template <class F>
  httplib::Server::Handler guarded(F handler) {
    return [handler](const httplib::Request& req, httplib::Response& res) {
      try {
        handler(req, res);
      } catch (const Refusal& r) {
        answer(res, r);
        if (r.status == 503) res.set_header("Retry-After", "1");
      }
    };
  }

  const ServeCommand& cmd_;
  std::vector<ServedScenario> scenarios_;
  std::vector<ServedSweep> sweeps_;
  JobSlots slots_;
  RunStore runs_;
  httplib::Server http_;
  int port_ = 0;
};

bool Server::host_allowed(const httplib::Request& req) const {
  // A page of another site must not reach a loopback server through a name that resolves
  // to it (DNS rebinding): the Host header must name the server.
  if (!loopback(cmd_.host)) return true;
  const std::string host = req.get_header_value("Host");
  const std::string port = std::string(":") + std::to_string(port_);
  for (const std::string& name :
       {url_host(cmd_.host), std::string("127.0.0.1"), std::string("localhost"), std::string("[::1]")}) {
    if (host == name + port) return true;
  }
  return false;
}

json Server::scenario_list() const {
  json list = json::array();
  for (const auto& s : scenarios_) {
    json entry = {{"id", s.id}, {"source", s.source}};
    try {
      const json doc = json::parse(s.text);
      entry["name"] = doc.value("name", s.id);
      entry["description"] = doc.value("description", "");
    } catch (const json::exception&) {
      entry["name"] = s.id;
      entry["description"] = "";
    }
    list.push_back(std::move(entry));
  }
  json sweeps = json::array();
  for (const auto& s : sweeps_) {
    sweeps.push_back(
        {{"name", s.name}, {"report", fs::exists(s.root / "report.html")}, {"files", "/sweeps/" + s.name + "/"}});
  }
  return {{"scenarios", std::move(list)}, {"sweeps", std::move(sweeps)}};
}

void Server::scenario(const std::string& id, httplib::Response& res) const {
  for (const auto& s : scenarios_) {
    if (s.id != id) continue;
    json body = {{"id", s.id}, {"source", s.source}};
    try {
      body["scenario"] = scenarios::parse_json(s.text, s.source);
      scenarios::parse_scenario(s.text, s.source, "");
      body["issues"] = json::array();
    } catch (const scenarios::InputError& e) {
      if (!body.contains("scenario")) body["scenario"] = nullptr;
      body["issues"] = issues_json(e.issues(), "");
    }
    answer(res, 200, body);
    return;
  }
  throw refusal(404, "no scenario \"" + id + "\" (see GET /api/scenarios)");
}

void Server::validate(const httplib::Request& req, httplib::Response& res) const {
  refuse_map(body_json(req), "");  // malformed JSON is a 400; anything else is the loader's to judge
  try {
    // The body as sent, so that the loader sees every value as written (1e999 too).
    const Scenario s = scenarios::parse_scenario(req.body, "request", "");
    answer(res, 200, {{"ok", true}, {"summary", summary_line(s)}, {"issues", json::array()}});
  } catch (const scenarios::InputError& e) {
    answer(res, 200, {{"ok", false}, {"issues", issues_json(e.issues(), "")}});
  }
}

void Server::plan(const httplib::Request& req, httplib::Response& res) {
  PlanRequest r = plan_request(body_json(req), cmd_.time_limit);
  JobSlots::Slot slot(slots_);
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  std::optional<Plan> p = detail::make_plan(r.scenario, r.method, r.overrides, false, error);
  if (!p) throw refusal(422, error);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  res.status = 200;
  res.set_header("Server-Timing", "plan;dur=" + std::to_string(ms));
  res.set_content(detail::plan_text(*p), "application/json");
}

void Server::run_request(const httplib::Request& req, httplib::Response& res) {
  PlanRequest r = plan_request(body_json(req), cmd_.time_limit);
  JobSlots::Slot slot(slots_);
  std::string error;
  std::optional<Plan> p = detail::make_plan(r.scenario, r.method, r.overrides, false, error);
  if (!p) throw refusal(422, error);
  detail::RunResult result;
  try {
    result = detail::execute_run(r.scenario, *p);
  } catch (const std::invalid_argument& e) {
    throw refusal(422, std::string("cannot execute: ") + e.what());
  }
  json body = json::parse(detail::run_text(result.record));
  if (result.execution) {
    body["trajectory"] = detail::trajectory_json(*result.execution);
    auto kept = std::make_shared<KeptRun>();
    kept->scenario = std::move(r.scenario);
    kept->plan = std::move(*p);
    kept->execution = std::move(*result.execution);
    const std::string id = runs_.add(std::move(kept));
    body["pictures"] = {{"still", "/api/runs/" + id + "/still.png"}, {"video", "/api/runs/" + id + "/video.mp4"}};
  }
  answer(res, 200, body);
}

void Server::picture(const std::string& id, const std::string& file, httplib::Response& res) {
  const std::shared_ptr<KeptRun> run = runs_.find(id);
  if (!run)
    throw refusal(404,
                  "no run \"" + id + "\" (the server keeps the last " + std::to_string(RunStore::kKept) + " runs)");
  std::string body;
  {
    JobSlots::Slot slot(slots_);
    static std::mutex render_mutex;  // one renderer at a time: OpenGL contexts are not free
    std::lock_guard lock(render_mutex);
    if (!run->pictures.count(file)) {
      const fs::path dir = fs::temp_directory_path() / ("freeway-serve-" + std::to_string(::getpid()));
      fs::create_directories(dir);
      const fs::path path = dir / (id + "-" + file);
      // The still at the page's size; the video smaller and at 15 frames per simulated
      // second, so that it is made in a few seconds.
      VisualOutputs v;
      const bool still = file == "still.png";
      v.width = still ? 960 : 640;
      v.height = still ? 540 : 360;
      if (!still) v.fps = 15;
      (still ? v.still : v.video) = path.string();
      std::string problems;
      detail::draw_pictures(run->scenario, run->plan, &run->execution, detail::planner_label(run->plan), v,
                            [&](detail::PictureProblem, const std::string& what) { problems += what + "; "; });
      std::ifstream in(path, std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      std::error_code ec;
      fs::remove(path, ec);
      if (!in || bytes.str().empty()) throw refusal(500, "the picture could not be made: " + problems);
      run->pictures[file] = bytes.str();
    }
    body = run->pictures[file];
  }
  res.status = 200;
  res.set_content(body, detail::content_type(file));
}

const ServedSweep& Server::sweep(const std::string& name) const {
  for (const auto& s : sweeps_) {
    if (s.name == name) return s;
  }
  throw refusal(404, "no sweep \"" + name + "\" is served (see GET /api/scenarios)");
}

void Server::sweep_results(const std::string& name, httplib::Response& res) const {
  const ServedSweep& s = sweep(name);
  std::ostringstream problems;
  const std::vector<RunRecord> records = read_results(s.root.string(), problems);
  json list = json::array();
  for (const RunRecord& r : records) list.push_back(json(r));
  json problem_lines = json::array();
  std::istringstream lines(problems.str());
  for (std::string line; std::getline(lines, line);) problem_lines.push_back(line);
  answer(res, 200, {{"name", s.name}, {"records", std::move(list)}, {"problems", std::move(problem_lines)}});
}

void Server::sweep_run(const std::string& name, const std::string& id, httplib::Response& res) const {
  const ServedSweep& s = sweep(name);
  std::ostringstream problems;
  for (const RunRecord& r : read_results(s.root.string(), problems)) {
    if (r.run.id != id) continue;
    json body = {{"record", json(r)}};
    try {
      body["scenario"] = origin_scenario(r.run.origin, s.root);
    } catch (const scenarios::InputError& e) {
      body["scenario"] = nullptr;
      body["scenario_error"] = e.issues().front().to_string();
    } catch (const std::exception& e) {
      body["scenario"] = nullptr;
      body["scenario_error"] = e.what();
    }
    answer(res, 200, body);
    return;
  }
  throw refusal(404, "no run \"" + id + "\" in sweep " + name);
}

void Server::sweep_file(const httplib::Request& req, httplib::Response& res) const {
  const std::string& name = req.matches[1];
  const ServedSweep& s = sweep(name);
  std::string reason;
  const std::string relative = req.path.substr(std::string("/sweeps/").size() + name.size() + 1);
  const auto file = detail::served_file(s.root, relative.empty() ? "report.html" : relative, req.target, reason);
  if (!file) throw refusal(reason == "no such file" || reason == "not a file" ? 404 : 403, reason);
  std::ifstream in(*file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  res.status = 200;
  res.set_content(bytes.str(), detail::content_type(file->filename().string()));
}

void Server::routes() {
  http_.set_payload_max_length(cmd_.max_body);
  http_.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!host_allowed(req)) {
      answer(res, 403, {{"error", "the Host header must name this server"}});
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.method == "POST" && req.get_header_value("Content-Type").rfind("application/json", 0) != 0) {
      answer(res, 415, {{"error", "POST bodies must be application/json"}});
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http_.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string reason = res.status == 404   ? "no such page or endpoint: " + req.path
                         : res.status == 413 ? "the request body is too large"
                                             : "HTTP " + std::to_string(res.status);
    answer(res, res.status, {{"error", reason}});
  });
  http_.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what += std::string(": ") + e.what();
    } catch (...) {
    }
    answer(res, 500, {{"error", what}});
  });

  auto page = [](const std::string& name) {
    return [name](const httplib::Request&, httplib::Response& res) {
      const detail::EmbeddedFile* f = detail::find_embedded(name);
      res.status = 200;
      res.set_content(std::string(f->body), detail::content_type(name));
    };
  };
  http_.Get("/", page("index.html"));
  for (std::size_t i = 0; i < detail::kEmbeddedFileCount; ++i) {
    const std::string name(detail::kEmbeddedFiles[i].name);
    if (name.rfind("scenarios/", 0) != 0) http_.Get("/" + name, page(name));
  }
  http_.Get("/api/methods",
            guarded([](const httplib::Request&, httplib::Response& res) { answer(res, 200, json(methods_json())); }));
  http_.Get("/api/scenarios",
            guarded([this](const httplib::Request&, httplib::Response& res) { answer(res, 200, scenario_list()); }));
  http_.Get(R"(/api/scenarios/((?:bundled|file)/[^/]+))",
            guarded([this](const httplib::Request& req, httplib::Response& res) { scenario(req.matches[1], res); }));
  http_.Post("/api/validate",
             guarded([this](const httplib::Request& req, httplib::Response& res) { validate(req, res); }));
  http_.Post("/api/plan", guarded([this](const httplib::Request& req, httplib::Response& res) { plan(req, res); }));
  http_.Post("/api/run",
             guarded([this](const httplib::Request& req, httplib::Response& res) { run_request(req, res); }));
  http_.Get(R"(/api/runs/([A-Za-z0-9]+)/(still\.png|video\.mp4))",
            guarded([this](const httplib::Request& req, httplib::Response& res) {
              picture(req.matches[1], req.matches[2], res);
            }));
  http_.Get(R"(/api/sweeps/([^/]+)/results)", guarded([this](const httplib::Request& req, httplib::Response& res) {
              sweep_results(req.matches[1], res);
            }));
  http_.Get(R"(/api/sweeps/([^/]+)/runs/([0-9a-f]+))",
            guarded([this](const httplib::Request& req, httplib::Response& res) {
              sweep_run(req.matches[1], req.matches[2], res);
            }));
  http_.Get(R"(/sweeps/([^/]+)/(.*))",
            guarded([this](const httplib::Request& req, httplib::Response& res) { sweep_file(req, res); }));
}

int Server::run(std::ostream& out, std::ostream& err) {
  routes();
  // SIGINT and SIGTERM stop the server from a thread that waits for them (httplib's
  // stop() is not for a signal handler); the worker threads inherit the blocked mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
  if (cmd_.port == 0) {
    port_ = http_.bind_to_any_port(cmd_.host);
  } else {
    port_ = http_.bind_to_port(cmd_.host, cmd_.port) ? cmd_.port : -1;
  }
  if (port_ <= 0) {
    err << "freeway serve: cannot listen on " << url_host(cmd_.host) << ":" << cmd_.port << "\n";
    return exit_bad_input;
  }
  out << "freeway serve: http://" << url_host(cmd_.host) << ":" << port_ << "/" << std::endl;
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    const timespec tick{0, 200'000'000};
    while (!done) {
      if (sigtimedwait(&stop_signals, nullptr, &tick) > 0) {
        http_.stop();
        return;
      }
    }
  });
  http_.listen_after_bind();
  done = true;
  watcher.join();
  std::error_code ec;
  fs::remove_all(fs::temp_directory_path() / ("freeway-serve-" + std::to_string(::getpid())), ec);
  out << "freeway serve: stopped" << std::endl;
  return exit_ok;
}

}  // namespace

int serve(const ServeCommand& cmd, std::ostream& out, std::ostream& err) {
  std::vector<ServedScenario> scenarios;
  for (std::size_t i = 0; i < detail::kEmbeddedFileCount; ++i) {
    const detail::EmbeddedFile& f = detail::kEmbeddedFiles[i];
    const std::string name(f.name);
    if (name.rfind("scenarios/", 0) != 0) continue;
    const std::string stem = fs::path(name).stem().string();
    scenarios.push_back({"bundled/" + stem, "bundled", std::string(f.body)});
  }
  std::vector<ServedSweep> sweeps;
  std::size_t files = 0;
  for (const std::string& path : cmd.paths) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      if (!fs::exists(fs::path(path) / "results.jsonl")) {
        err << "freeway serve: " << path << ": not a sweep folder (no results.jsonl)\n";
        return exit_bad_input;
      }
      const fs::path root = fs::canonical(path, ec);
      std::string name = root.filename().string();
      for (int n = 2; std::any_of(sweeps.begin(), sweeps.end(), [&](const auto& s) { return s.name == name; }); ++n) {
        name = root.filename().string() + "-" + std::to_string(n);
      }
      sweeps.push_back({name, root});
      continue;
    }
    try {
      scenarios.push_back({"file/" + std::to_string(files++), path, scenarios::read_text_file(path)});
    } catch (const scenarios::InputError& e) {
      err << e.issues().front().to_string() << "\n";
      return exit_bad_input;
    }
  }
  if (cmd.jobs == 0) {
    err << "freeway serve: --jobs must be at least 1\n";
    return exit_bad_input;
  }
  detail::register_planners();
  Server server(cmd, std::move(scenarios), std::move(sweeps));
  return server.run(out, err);
}

}  // namespace freeway::harness
