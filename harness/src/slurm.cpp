// `freeway slurm`: the job-array and merge scripts, their submission with sbatch, the
// status of a submitted sweep and the resubmission of its unfinished tasks.

#include "freeway/harness/slurm.hpp"

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "freeway/harness/commands.hpp"
#include "freeway/harness/sweep.hpp"
#include "freeway/scenarios/load.hpp"
#include "harness_detail.hpp"
#include "slurm_detail.hpp"
#include "sweep_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// slurm.json

std::size_t SlurmJob::shard_runs(int task) const {
  if (tasks < 1 || task < 0 || task >= tasks) return 0;
  const std::size_t n = static_cast<std::size_t>(tasks);
  return runs / n + (static_cast<std::size_t>(task) < runs % n ? 1 : 0);
}

void to_json(json& j, const SlurmJob& job) {
  json subs = json::array();
  for (const SlurmJob::Submission& s : job.submissions) {
    subs.push_back(
        {{"array_job", s.array_job}, {"tasks", s.tasks}, {"merge_job", s.merge_job}, {"submitted", s.submitted}});
  }
  j = json{{"format", "freeway/slurm@1"},
           {"name", job.name},
           {"sweep", job.sweep},
           {"freeway", job.freeway},
           {"runs", job.runs},
           {"tasks", job.tasks},
           {"partition", job.options.partition},
           {"time", job.options.time},
           {"cpus_per_task", job.options.cpus_per_task},
           {"mem", job.options.mem},
           {"sbatch_args", job.options.sbatch_args},
           {"submissions", subs}};
}

namespace {

[[noreturn]] void bad(const std::string& pointer, const std::string& reason) {
  throw std::invalid_argument(pointer + ": " + reason);
}

const json& member(const json& j, const std::string& pointer, const char* key, json::value_t kind) {
  if (!j.contains(key)) bad(pointer, std::string("missing key \"") + key + "\"");
  const json& v = j.at(key);
  const bool ok = kind == json::value_t::number_unsigned ? v.is_number_unsigned() : v.type() == kind;
  if (!ok) bad(pointer + "/" + key, std::string("expected ") + json(kind).type_name() + ", got " + v.type_name());
  return v;
}

std::string text_of(const json& j, const std::string& pointer, const char* key) {
  return member(j, pointer, key, json::value_t::string).get<std::string>();
}

std::uint64_t count_of(const json& j, const std::string& pointer, const char* key) {
  return member(j, pointer, key, json::value_t::number_unsigned).get<std::uint64_t>();
}

}  // namespace

void from_json(const json& j, SlurmJob& job) {
  if (!j.is_object()) bad("", "expected an object");
  if (text_of(j, "", "format") != "freeway/slurm@1") bad("/format", "expected \"freeway/slurm@1\"");
  job.name = text_of(j, "", "name");
  job.sweep = text_of(j, "", "sweep");
  job.freeway = text_of(j, "", "freeway");
  job.runs = count_of(j, "", "runs");
  const std::uint64_t tasks = count_of(j, "", "tasks");
  if (tasks < 1 || tasks > 1000000) bad("/tasks", "must be between 1 and 1000000");
  job.tasks = static_cast<int>(tasks);
  job.options.partition = text_of(j, "", "partition");
  job.options.time = text_of(j, "", "time");
  job.options.cpus_per_task = static_cast<int>(count_of(j, "", "cpus_per_task"));
  job.options.mem = text_of(j, "", "mem");
  job.options.sbatch_args.clear();
  const json& args = member(j, "", "sbatch_args", json::value_t::array);
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!args[i].is_string()) bad("/sbatch_args/" + std::to_string(i), "expected string");
    job.options.sbatch_args.push_back(args[i].get<std::string>());
  }
  job.submissions.clear();
  const json& subs = member(j, "", "submissions", json::value_t::array);
  for (std::size_t i = 0; i < subs.size(); ++i) {
    const std::string p = "/submissions/" + std::to_string(i);
    if (!subs[i].is_object()) bad(p, "expected object");
    SlurmJob::Submission s;
    s.array_job = text_of(subs[i], p, "array_job");
    s.merge_job = text_of(subs[i], p, "merge_job");
    s.submitted = text_of(subs[i], p, "submitted");
    const json& t = member(subs[i], p, "tasks", json::value_t::array);
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!t[k].is_number_unsigned() || t[k].get<std::uint64_t>() >= tasks) {
        bad(p + "/tasks/" + std::to_string(k), "expected a task id below " + std::to_string(tasks));
      }
      s.tasks.push_back(t[k].get<int>());
    }
    job.submissions.push_back(std::move(s));
  }
}

// ---------------------------------------------------------------------------------------
// Quoting

std::string shell_quote(const std::string& s) {
  static const std::regex safe("[A-Za-z0-9_./:=+,@%^-]+");
  if (std::regex_match(s, safe)) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

namespace {

/// A word on an `#SBATCH` line. sbatch splits the line at spaces outside quotes; inside
/// double quotes a backslash escapes the next character. Nothing else is special there.
std::string directive_value(const std::string& s) {
  static const std::regex safe("[A-Za-z0-9_./:=+,@%-]+");
  if (std::regex_match(s, safe)) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

/// A folder in an sbatch file name pattern, where '%' starts a replacement: "%%" is one.
std::string pattern_literal(const std::string& s) {
  std::string q;
  for (char c : s) q += c == '%' ? std::string("%%") : std::string(1, c);
  return q;
}

std::string command_text(const std::vector<std::string>& argv) {
  std::string t;
  for (const std::string& a : argv) {
    if (!t.empty()) t += ' ';
    t += shell_quote(a);
  }
  return t;
}

std::string job_name(const std::string& sweep_name) {
  std::string n = "freeway-";
  for (char c : sweep_name) n += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ? c : '-';
  return n;
}

// ---------------------------------------------------------------------------------------
// Checks of the options

std::string check_options(const SlurmOptions& o) {
  if (!o.partition.empty() && !std::regex_match(o.partition, std::regex("[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*"))) {
    return "--partition: expected partition names (letters, digits, '_', '.', '-', comma-separated), got \"" +
           o.partition + "\"";
  }
  if (!o.time.empty() && !std::regex_match(o.time, std::regex("([0-9]+-)?[0-9]+(:[0-9]+){0,2}|UNLIMITED|INFINITE"))) {
    return "--time: expected a Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS), got \"" + o.time + "\"";
  }
  if (o.cpus_per_task < 1) return "--cpus-per-task: must be >= 1";
  if (!o.mem.empty() && !std::regex_match(o.mem, std::regex("[0-9]+[KMGT]?"))) {
    return "--mem: expected a size such as 4000, 500M or 4G, got \"" + o.mem + "\"";
  }
  for (const std::string& a : o.sbatch_args) {
    if (a.empty() || a[0] != '-')
      return "--sbatch-arg: expected an sbatch option (starting with '-'), got \"" + a + "\"";
  }
  return "";
}

// ---------------------------------------------------------------------------------------
// The scripts

std::vector<std::string> common_directives(const SlurmOptions& o) {
  std::vector<std::string> d;
  if (!o.partition.empty()) d.push_back("--partition=" + o.partition);
  if (!o.time.empty()) d.push_back("--time=" + o.time);
  if (!o.mem.empty()) d.push_back("--mem=" + o.mem);
  return d;
}

std::string header(const std::vector<std::string>& directives) {
  std::string t;
  for (const std::string& d : directives) t += "#SBATCH " + directive_value(d) + "\n";
  return t;
}

std::string array_script(const SlurmJob& job, const std::string& dir) {
  const std::string n = std::to_string(job.tasks);
  std::vector<std::string> d = {"--job-name=" + job_name(job.name), "--array=0-" + std::to_string(job.tasks - 1),
                                "--cpus-per-task=" + std::to_string(job.options.cpus_per_task)};
  for (const std::string& c : common_directives(job.options)) d.push_back(c);
  d.push_back("--output=" + pattern_literal(dir) + "/logs/sweep-%A_%a.out");
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# freeway sweep \"" << job.name << "\" as a Slurm job array, written by `freeway slurm`.\n"
    << "# Array task i runs shard i+1 of " << n << " into shards/i of the sweep folder; --resume lets a\n"
    << "# requeued or resubmitted task continue where it stopped. The merge job (merge.sbatch) runs after.\n"
    << header(d) << "set -euo pipefail\n"
    << "freeway=" << shell_quote(job.freeway) << "\n"
    << "sweep=" << shell_quote(job.sweep) << "\n"
    << "dir=" << shell_quote(dir) << "\n"
    << "task=\"${SLURM_ARRAY_TASK_ID:?run this script as a Slurm array task (sbatch)}\"\n"
    << "exec \"$freeway\" sweep \"$sweep\" --shard \"$((task + 1))/" << n << "\" --out \"$dir/shards/$task\" --resume "
    << "--jobs " << job.options.cpus_per_task << "\n";
  return s.str();
}

std::string merge_script(const SlurmJob& job, const std::string& dir) {
  std::vector<std::string> d = {"--job-name=" + job_name(job.name) + "-merge", "--cpus-per-task=1"};
  for (const std::string& c : common_directives(job.options)) d.push_back(c);
  d.push_back("--output=" + pattern_literal(dir) + "/logs/merge-%j.out");
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# The merge of freeway sweep \"" << job.name << "\", written by `freeway slurm`: submitted with\n"
    << "# --dependency=afterany on the array, it merges the " << job.tasks << " shards into the sweep folder,\n"
    << "# writes the reports and ends with `freeway slurm --status` (exit 1 while a shard is incomplete).\n"
    << header(d) << "set -euo pipefail\n"
    << "freeway=" << shell_quote(job.freeway) << "\n"
    << "dir=" << shell_quote(dir) << "\n"
    << "shards=()\n"
    << "for ((i = 0; i < " << job.tasks << "; i++)); do shards+=(\"$dir/shards/$i\"); done\n"
    << "\"$freeway\" merge \"${shards[@]}\" --out \"$dir\"\n"
    << "exec \"$freeway\" slurm --status \"$dir\"\n";
  return s.str();
}

std::string job_path(const std::string& dir) {
  return (fs::path(dir) / "slurm.json").string();
}
std::string array_script_path(const std::string& dir) {
  return (fs::path(dir) / "sweep.sbatch").string();
}
std::string merge_script_path(const std::string& dir) {
  return (fs::path(dir) / "merge.sbatch").string();
}
std::string shard_dir(const std::string& dir, int task) {
  return (fs::path(dir) / "shards" / std::to_string(task)).string();
}

bool write_job(const std::string& dir, const SlurmJob& job, std::ostream& err) {
  return detail::write_file(job_path(dir), json(job).dump(2) + "\n", err);
}

/// DIR/slurm.json, or nullopt after reporting why not.
std::optional<SlurmJob> read_job(const std::string& dir, std::ostream& err) {
  const std::string path = job_path(dir);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    err << "freeway slurm: " << path << ": no such file; is " << dir << " a folder written by `freeway slurm`?\n";
    return std::nullopt;
  }
  try {
    const json j = json::parse(scenarios::read_text_file(path));
    return j.get<SlurmJob>();
  } catch (const json::parse_error& e) {
    err << path << ": not JSON: " << e.what() << "\n";
  } catch (const std::exception& e) {
    err << path << ": " << e.what() << "\n";
  }
  return std::nullopt;
}

std::string task_list(const std::vector<int>& tasks) {
  std::string t;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t k = i;
    while (k + 1 < tasks.size() && tasks[k + 1] == tasks[k] + 1) ++k;
    if (!t.empty()) t += ',';
    t += std::to_string(tasks[i]);
    if (k > i) t += "-" + std::to_string(tasks[k]);
    i = k + 1;
  }
  return t;
}

/// The sbatch commands of one submission: the array (all tasks, or --array=LIST), then
/// the merge after it and after `also_after` (jobs still active).
std::vector<std::string> array_command(const SlurmJob& job, const std::string& dir, const std::vector<int>* tasks) {
  std::vector<std::string> a = {"sbatch", "--parsable"};
  if (tasks) a.push_back("--array=" + task_list(*tasks));
  for (const std::string& x : job.options.sbatch_args) a.push_back(x);
  a.push_back(array_script_path(dir));
  return a;
}

std::vector<std::string> merge_command(const SlurmJob& job, const std::string& dir, const std::string& after) {
  std::vector<std::string> a = {"sbatch", "--parsable"};
  if (!after.empty()) a.push_back("--dependency=afterany:" + after);
  for (const std::string& x : job.options.sbatch_args) a.push_back(x);
  a.push_back(merge_script_path(dir));
  return a;
}

/// Runs sbatch; the job id it prints (--parsable: "ID" or "ID;CLUSTER"), or "" after
/// reporting why not.
std::string sbatch(const std::vector<std::string>& argv, std::ostream& err) {
  const detail::ProgramResult r = detail::run_program(argv);
  if (!r.started) {
    err << "freeway slurm: cannot run sbatch: " << r.error
        << " (is Slurm's client, Debian's slurm-client, installed?)\n";
    return "";
  }
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    err << "freeway slurm: " << command_text(argv) << " failed (exit " << r.code << "): " << r.err << r.out;
    if (!r.err.empty() && r.err.back() != '\n') err << "\n";
    return "";
  }
  return id;
}

/// Submits the array (all tasks, or `tasks`) and the merge after it and after
/// `also_after`; records the submission in slurm.json.
int submit(SlurmJob& job, const std::string& dir, const std::vector<int>& tasks, bool all,
           const std::vector<std::string>& also_after, bool dry_run, std::ostream& out, std::ostream& err) {
  const std::vector<std::string> array_cmd = array_command(job, dir, all ? nullptr : &tasks);
  if (dry_run) {
    std::string after = "ARRAY_JOB";
    for (const std::string& a : also_after) after += ":" + a;
    out << "would submit the array (tasks " << task_list(tasks) << "), then the merge after it:\n  "
        << command_text(array_cmd) << "\n  " << command_text(merge_command(job, dir, after)) << "\n";
    return exit_ok;
  }
  const std::string array_job = sbatch(array_cmd, err);
  if (array_job.empty()) return exit_bad_input;
  std::string after = array_job;
  for (const std::string& a : also_after) after += ":" + a;
  SlurmJob::Submission s{array_job, tasks, "", detail::iso_now()};
  const std::string merge_job = sbatch(merge_command(job, dir, after), err);
  s.merge_job = merge_job;
  job.submissions.push_back(s);
  if (!write_job(dir, job, err)) return exit_bad_input;
  if (merge_job.empty()) {
    err << "freeway slurm: the array job " << array_job << " was submitted but not its merge; run `freeway slurm "
        << "--resubmit " << dir << "` once it has ended\n";
    return exit_bad_input;
  }
  out << "submitted array job " << array_job << " (tasks " << task_list(tasks) << " of " << job.tasks
      << ") and merge job " << merge_job << " (after " << after << ")\n"
      << "status: freeway slurm --status " << shell_quote(dir) << "\n";
  return exit_ok;
}

// ---------------------------------------------------------------------------------------
// The state of the array tasks

/// Slurm's states of a job that is not over yet.
bool active_state(const std::string& state) {
  static const std::set<std::string> active = {"PENDING",   "RUNNING",       "CONFIGURING", "COMPLETING",
                                               "SUSPENDED", "REQUEUED",      "REQUEUE_FED", "REQUEUE_HOLD",
                                               "RESIZING",  "RESV_DEL_HOLD", "SIGNALING",   "STAGE_OUT"};
  return active.count(state.substr(0, state.find(' '))) > 0;
}

/// Adds the tasks of an array job id field ("12_3", "12_[0-2,5]") with `state`.
void add_tasks(const std::string& field, const std::string& array_job, const std::string& state,
               std::map<int, std::string>& states) {
  const std::string prefix = array_job + "_";
  if (field.rfind(prefix, 0) != 0) return;
  std::string rest = field.substr(prefix.size());
  if (!rest.empty() && rest.front() == '[') rest = rest.substr(1, rest.find_first_of("]%") - 1);
  std::istringstream parts(rest);
  std::string part;
  while (std::getline(parts, part, ',')) {
    std::smatch m;
    if (!std::regex_match(part, m, std::regex("([0-9]{1,9})(-([0-9]{1,9}))?"))) continue;
    const int lo = std::stoi(m[1]);
    const int hi = m[3].matched ? std::stoi(m[3]) : lo;
    for (int t = lo; t <= hi && t - lo < 1000000; ++t) states[t] = state;
  }
}

struct TaskStates {
  std::string source;                                        ///< "sacct", "squeue" or ""
  std::map<std::string, std::map<int, std::string>> states;  ///< array job -> task -> state
  std::set<std::string> active_jobs;                         ///< jobs (arrays, merges) not over yet
};

TaskStates query_states(const SlurmJob& job) {
  TaskStates ts;
  if (job.submissions.empty()) return ts;
  std::string ids;
  for (const SlurmJob::Submission& s : job.submissions) {
    for (const std::string* id : {&s.array_job, &s.merge_job}) {
      if (id->empty()) continue;
      if (!ids.empty()) ids += ',';
      ids += *id;
    }
  }
  auto parse = [&](const std::string& text) {
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      const auto bar = line.find('|');
      if (bar == std::string::npos) continue;
      const std::string field = line.substr(0, bar), state = line.substr(bar + 1);
      for (const SlurmJob::Submission& s : job.submissions) {
        add_tasks(field, s.array_job, state, ts.states[s.array_job]);
        const std::string base = field.substr(0, field.find('_'));
        if ((base == s.array_job || base == s.merge_job) && active_state(state)) ts.active_jobs.insert(base);
      }
    }
  };
  const detail::ProgramResult acct = detail::run_program(
      {"sacct", "--noheader", "--parsable2", "--allocations", "--jobs=" + ids, "--format=JobID,State"});
  if (acct.started && acct.code == 0) {
    ts.source = "sacct";
    parse(acct.out);
    return ts;
  }
  auto squeue = [](const std::string& jobs) {
    return detail::run_program({"squeue", "--noheader", "--array", "--states=all", "--jobs=" + jobs, "--format=%i|%T"});
  };
  const detail::ProgramResult queue = squeue(ids);
  if (queue.started && queue.code == 0) {
    ts.source = "squeue";
    parse(queue.out);
  } else if (queue.started && job.submissions.size() > 1) {
    // squeue refuses the whole list when it no longer knows one of the jobs: ask for
    // each submission's jobs alone.
    for (const SlurmJob::Submission& s : job.submissions) {
      const std::string jobs =
          s.array_job.empty() || s.merge_job.empty() ? s.array_job + s.merge_job : s.array_job + "," + s.merge_job;
      if (jobs.empty()) continue;
      const detail::ProgramResult one = squeue(jobs);
      if (!one.started || one.code != 0) continue;
      ts.source = "squeue";
      parse(one.out);
    }
  }
  return ts;
}

struct ShardState {
  int task = 0;
  std::size_t recorded = 0, runs = 0;
  std::string array_job;  ///< the job of its last submission
  std::string state;      ///< Slurm's, or "" when Slurm does not know it
  bool complete() const { return recorded >= runs; }
  bool active() const { return active_state(state); }
};

std::vector<ShardState> shard_states(const SlurmJob& job, const std::string& dir, const TaskStates& ts) {
  std::vector<ShardState> out;
  for (int t = 0; t < job.tasks; ++t) {
    ShardState s;
    s.task = t;
    s.runs = job.shard_runs(t);
    std::ostringstream ignored;
    s.recorded = read_results(shard_dir(dir, t), ignored).size();
    for (const SlurmJob::Submission& sub : job.submissions) {
      if (std::find(sub.tasks.begin(), sub.tasks.end(), t) != sub.tasks.end()) s.array_job = sub.array_job;
    }
    if (!s.array_job.empty() && ts.states.count(s.array_job)) {
      const auto& m = ts.states.at(s.array_job);
      if (m.count(t)) s.state = m.at(t);
    }
    out.push_back(s);
  }
  return out;
}

/// The tasks to submit again: incomplete, and neither queued nor running.
std::vector<int> unfinished(const std::vector<ShardState>& shards) {
  std::vector<int> t;
  for (const ShardState& s : shards) {
    if (!s.complete() && !s.active()) t.push_back(s.task);
  }
  return t;
}

std::string resubmit_command(const SlurmJob& job, const std::string& dir) {
  return shell_quote(job.freeway) + " slurm --resubmit " + shell_quote(dir);
}

std::string absolute(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal().string();
}

std::string this_program() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("freeway") : p.string();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// freeway slurm SWEEP --out DIR --tasks N

int slurm_submit(const SlurmCommand& cmd, std::ostream& out, std::ostream& err) {
  if (cmd.out_dir.empty()) {
    err << "freeway slurm: --out DIR is required\n";
    return exit_bad_input;
  }
  if (const std::string problem = check_options(cmd.options); !problem.empty()) {
    err << "freeway slurm: " << problem << "\n";
    return exit_bad_input;
  }
  Sweep sw;
  try {
    sw = load_sweep(cmd.sweep_path);
  } catch (const scenarios::InputError& e) {
    for (const auto& issue : e.issues()) err << issue.to_string() << "\n";
    return exit_bad_input;
  }
  if (cmd.tasks < 1 || static_cast<std::size_t>(cmd.tasks) > sw.runs.size()) {
    err << "freeway slurm: --tasks must be between 1 and the sweep's " << sw.runs.size() << " runs, got " << cmd.tasks
        << "\n";
    return exit_bad_input;
  }
  const std::string dir = absolute(cmd.out_dir);
  std::error_code ec;
  if (fs::exists(job_path(dir), ec)) {
    std::ostringstream ignored;
    const std::optional<SlurmJob> previous = read_job(dir, ignored);
    if (!previous || !previous->submissions.empty()) {
      err << "freeway slurm: " << dir << " already holds a submitted sweep; see `freeway slurm --status " << dir
          << "` and `--resubmit`, or choose another --out\n";
      return exit_bad_input;
    }
  }
  SlurmJob job;
  job.name = sw.spec.name;
  job.sweep = absolute(cmd.sweep_path);
  job.freeway = cmd.freeway.empty() ? this_program() : absolute(cmd.freeway);
  job.runs = sw.runs.size();
  job.tasks = cmd.tasks;
  job.options = cmd.options;
  fs::create_directories(fs::path(dir) / "logs", ec);
  for (int t = 0; t < job.tasks && !ec; ++t) {
    // An empty results file per shard, so the merge finds every folder even when a task
    // never started.
    fs::create_directories(shard_dir(dir, t), ec);
    if (!ec && !fs::exists(detail::results_path(shard_dir(dir, t)), ec)) {
      std::ofstream(detail::results_path(shard_dir(dir, t)), std::ios::app);
    }
  }
  if (ec) {
    err << "freeway slurm: cannot create the folders in " << dir << ": " << ec.message() << "\n";
    return exit_bad_input;
  }
  if (!detail::write_file(array_script_path(dir), array_script(job, dir), err) ||
      !detail::write_file(merge_script_path(dir), merge_script(job, dir), err) || !write_job(dir, job, err)) {
    return exit_bad_input;
  }
  out << "sweep " << job.name << ": " << job.runs << " runs in " << job.tasks << " array tasks; scripts "
      << array_script_path(dir) << " and " << merge_script_path(dir) << "\n";
  std::vector<int> all(static_cast<std::size_t>(job.tasks));
  for (int t = 0; t < job.tasks; ++t) all[static_cast<std::size_t>(t)] = t;
  return submit(job, dir, all, true, {}, cmd.dry_run, out, err);
}

// ---------------------------------------------------------------------------------------
// freeway slurm --status DIR

int slurm_status(const std::string& dir_arg, std::ostream& out, std::ostream& err) {
  const std::string dir = absolute(dir_arg);
  const std::optional<SlurmJob> job = read_job(dir, err);
  if (!job) return exit_bad_input;
  const TaskStates ts = query_states(*job);
  const std::vector<ShardState> shards = shard_states(*job, dir, ts);
  out << "sweep " << job->name << ": " << job->runs << " runs in " << job->tasks << " shards";
  if (job->submissions.empty()) {
    out << "; not submitted yet\n";
  } else {
    out << "; array job " << job->submissions.front().array_job << ", merge job " << job->submissions.front().merge_job;
    for (std::size_t i = 1; i < job->submissions.size(); ++i) {
      const SlurmJob::Submission& sub = job->submissions[i];
      if (sub.array_job.empty()) {
        out << "; merge job " << sub.merge_job << " alone";
      } else {
        out << "; resubmitted: array job " << sub.array_job << " (tasks " << task_list(sub.tasks) << "), merge job "
            << sub.merge_job;
      }
    }
    out << "\n";
  }
  if (!job->submissions.empty()) {
    out << "task states: "
        << (ts.source == "sacct"    ? "sacct"
            : ts.source == "squeue" ? "squeue for queued and running tasks (no accounting), the shard folders otherwise"
                                    : "the shard folders (neither sacct nor squeue answered)")
        << "\n";
  }
  std::size_t recorded = 0;
  int complete = 0;
  for (const ShardState& s : shards) {
    recorded += std::min(s.recorded, s.runs);
    complete += s.complete() ? 1 : 0;
    std::string state = s.state;
    if (state.empty()) state = s.complete() ? "ended" : (s.array_job.empty() ? "not submitted" : "ended early");
    out << "  task " << s.task << " (shard " << s.task + 1 << "/" << job->tasks << "): " << s.recorded << "/" << s.runs
        << " runs recorded, " << (s.complete() ? "complete" : "incomplete") << "; "
        << (s.array_job.empty() ? "" : "job " + s.array_job + "_" + std::to_string(s.task) + " ") << state << "\n";
  }
  out << complete << " of " << job->tasks << " shards complete, " << recorded << " of " << job->runs
      << " runs recorded\n";
  std::ostringstream ignored;
  const std::size_t merged = read_results(dir, ignored).size();
  out << "merged: " << merged << " of " << job->runs << " runs in " << detail::results_path(dir) << "\n";
  std::vector<int> running;
  for (const ShardState& s : shards) {
    if (!s.complete() && s.active()) running.push_back(s.task);
  }
  if (!running.empty()) out << "queued or running: tasks " << task_list(running) << "\n";
  const std::vector<int> left = unfinished(shards);
  if (!left.empty()) {
    out << "unfinished tasks: " << task_list(left) << "\n"
        << "resubmit them and the merge: " << resubmit_command(*job, dir) << "\n"
        << "  (that is: " << command_text(array_command(*job, dir, &left)) << ", then "
        << command_text(merge_command(*job, dir, "ARRAY_JOB")) << ")\n";
  }
  return complete == job->tasks ? exit_ok : exit_negative;
}

// ---------------------------------------------------------------------------------------
// freeway slurm --resubmit DIR

int slurm_resubmit(const std::string& dir_arg, bool dry_run, std::ostream& out, std::ostream& err) {
  const std::string dir = absolute(dir_arg);
  std::optional<SlurmJob> job = read_job(dir, err);
  if (!job) return exit_bad_input;
  const TaskStates ts = query_states(*job);
  const std::vector<ShardState> shards = shard_states(*job, dir, ts);
  const std::vector<int> left = unfinished(shards);
  if (left.empty()) {
    const bool complete = std::all_of(shards.begin(), shards.end(), [](const ShardState& s) { return s.complete(); });
    std::ostringstream ignored;
    if (!complete || !ts.active_jobs.empty() || read_results(dir, ignored).size() >= job->runs) {
      out << "freeway slurm: nothing to resubmit: every shard is complete or still queued or running\n";
      return exit_ok;
    }
    // Every shard is complete but their merge is not (its submission or its job failed).
    const std::vector<std::string> merge_cmd = merge_command(*job, dir, "");
    if (dry_run) {
      out << "would submit the merge:\n  " << command_text(merge_cmd) << "\n";
      return exit_ok;
    }
    const std::string merge_job = sbatch(merge_cmd, err);
    if (merge_job.empty()) return exit_bad_input;
    job->submissions.push_back({"", {}, merge_job, detail::iso_now()});
    if (!write_job(dir, *job, err)) return exit_bad_input;
    out << "every shard is complete; submitted merge job " << merge_job << "\n";
    return exit_ok;
  }
  // The new merge waits for the jobs of this folder still going, so it is the last.
  const std::vector<std::string> after(ts.active_jobs.begin(), ts.active_jobs.end());
  return submit(*job, dir, left, false, after, dry_run, out, err);
}

}  // namespace freeway::harness
