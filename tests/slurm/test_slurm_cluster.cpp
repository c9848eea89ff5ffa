// `freeway slurm` on a real single-node Slurm cluster (support_slurm_cluster.hpp), started once for
// both cases: the demo sweep as a 4-task array merges to the results of a local run, and a
// task cancelled mid-run is reported by --status, resubmitted and completes the same
// results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>

#include "../harness/support_sweep.hpp"
#include "freeway/harness/slurm.hpp"
#include "support_slurm_cluster.hpp"

namespace {

using namespace sweep_test;
using freeway::harness::shell_quote;
using slurm_test::Cluster;
using slurm_test::shell;
using ::testing::HasSubstr;
using ::testing::Not;

Cluster* cluster = nullptr;

class ClusterEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    cluster = new Cluster();
    const std::string problem = cluster->start();
    ASSERT_EQ(problem, "") << "the Slurm test cluster did not start";
  }
  void TearDown() override {
    delete cluster;
    cluster = nullptr;
  }
};

const auto* const environment = ::testing::AddGlobalTestEnvironment(new ClusterEnvironment);

std::string demo_sweep() {
  return std::string(FREEWAY_SCENARIO_DIR) + "/../sweeps/demo.json";
}

struct Submitted {
  std::string array_job, merge_job;
};

/// The job ids `freeway slurm` printed ("submitted array job A (...) and merge job M").
Submitted job_ids(const std::string& out) {
  std::smatch m;
  Submitted s;
  if (std::regex_search(out, m, std::regex("submitted array job ([0-9]+) .* and merge job ([0-9]+)"))) {
    s.array_job = m[1];
    s.merge_job = m[2];
  }
  return s;
}

/// The state squeue gives a job ("" once Slurm has forgotten it).
std::string job_state(const std::string& job) {
  const slurm_test::Output o = shell("squeue --noheader --states=all --array --format=%T --jobs=" + job);
  return o.code == 0 ? o.text.substr(0, o.text.find('\n')) : "";
}

bool ended(const std::string& job) {
  const std::string s = job_state(job);
  for (const char* over : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL"}) {
    if (s.rfind(over, 0) == 0) return true;
  }
  return s.empty();
}

/// Waits for a job to end; its state then.
std::string wait_for_end(const std::string& job, double seconds) {
  Cluster::wait_for([&] { return ended(job); }, seconds);
  return job_state(job);
}

std::size_t lines_in(const std::string& path) {
  const std::string t = read_file(path);
  return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

/// summary.json without the wall-clock aggregates.
json summary_without_timings(const std::string& dir) {
  json s = json::parse(read_file(dir + "/summary.json"));
  std::function<void(json&)> strip = [&](json& j) {
    if (j.is_object()) {
      for (const char* t : {"plan_ms", "sim_ms", "render_ms", "total_ms"}) j.erase(t);
      for (auto& [k, v] : j.items()) strip(v);
    } else if (j.is_array()) {
      for (json& v : j) strip(v);
    }
  };
  strip(s);
  return s;
}

/// The merged folder holds what a local run of the same sweep wrote: the same records
/// (timings aside), in run order, the same summaries, and every picture they name.
void expect_same_results(const std::string& merged, const std::string& local) {
  const auto want = by_id(local);
  EXPECT_EQ(by_id(merged).size(), want.size());
  EXPECT_TRUE(by_id(merged) == want) << "the merged records differ from the local run's";
  std::vector<json> lines = raw_lines(merged);
  ASSERT_EQ(lines.size(), want.size());
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i]["index"], i);
  EXPECT_EQ(csv_without_timings(merged + "/summary.csv"), csv_without_timings(local + "/summary.csv"));
  EXPECT_EQ(summary_without_timings(merged), summary_without_timings(local));
  for (const json& line : lines) {
    for (const char* picture : {"still", "video"}) {
      if (line.contains(picture)) {
        EXPECT_TRUE(fs::exists(merged + "/" + line[picture].get<std::string>())) << line[picture];
      }
    }
  }
}

TEST(SlurmCluster, DemoSweepAsAFourTaskArrayMergesToTheLocalResults) {
  const std::string dir = fresh_dir("slurm-demo"), local = fresh_dir("slurm-demo-local");
  const auto r = run_cli("slurm " + demo_sweep() + " --out " + dir + " --tasks 4 --time 00:10:00");
  ASSERT_EQ(r.code, 0) << r.out;
  const Submitted ids = job_ids(r.out);
  ASSERT_FALSE(ids.merge_job.empty()) << r.out;
  // The local run while the cluster works.
  ASSERT_EQ(run_cli("sweep " + demo_sweep() + " --out " + local + " --jobs 2").code, 0);
  const std::string state = wait_for_end(ids.merge_job, 400);
  ASSERT_EQ(state, "COMPLETED") << read_file(dir + "/logs/merge-" + ids.merge_job + ".out") << cluster->logs();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(job_state(ids.array_job + "_" + std::to_string(t)), "COMPLETED") << t;
  expect_same_results(dir, local);
  // The merge job's log ends with the status: every shard complete.
  const std::string log = read_file(dir + "/logs/merge-" + ids.merge_job + ".out");
  EXPECT_THAT(log, HasSubstr("merged 4 folders: 92 runs of 92"));
  EXPECT_THAT(log, HasSubstr("4 of 4 shards complete, 92 of 92 runs recorded"));
  const auto status = run_cli("slurm --status " + dir);
  EXPECT_EQ(status.code, 0) << status.out;
  EXPECT_THAT(status.out,
              HasSubstr("task 3 (shard 4/4): 23/23 runs recorded, complete; job " + ids.array_job + "_3 COMPLETED"));
  EXPECT_THAT(status.out, Not(HasSubstr("unfinished")));
  if (!HasFailure()) {
    fs::remove_all(dir);
    fs::remove_all(local);
  }
}

TEST(SlurmCluster, ACancelledTaskIsReportedResubmittedAndCompletes) {
  const std::string sweep = fixture("cancel.json");
  // A folder with a space: sbatch reads the quoted #SBATCH --output line, the shell the
  // quoted paths.
  const std::string dir = fresh_dir("slurm cancel"), local = fresh_dir("slurm-cancel-local");
  const auto r = run_cli("slurm " + sweep + " --out " + shell_quote(dir) + " --tasks 2 --time 5:00");
  ASSERT_EQ(r.code, 0) << r.out;
  const Submitted first = job_ids(r.out);
  ASSERT_FALSE(first.merge_job.empty()) << r.out;

  // Cancel task 1 once it has recorded a few of its 16 runs.
  const std::string shard = dir + "/shards/1/results.jsonl";
  const std::string task = first.array_job + "_1";
  ASSERT_TRUE(Cluster::wait_for([&] { return lines_in(shard) >= 3 || ended(task); }, 120)) << cluster->logs();
  ASSERT_EQ(shell("scancel " + task).code, 0);
  ASSERT_EQ(wait_for_end(task, 60), "CANCELLED");
  const std::size_t at_cancel = lines_in(shard);
  ASSERT_LT(at_cancel, 16u) << "the task finished before it was cancelled";
  EXPECT_EQ(wait_for_end(first.merge_job, 120), "FAILED") << "the merge ends with the status: a shard is incomplete";

  const auto status = run_cli("slurm --status " + shell_quote(dir));
  EXPECT_EQ(status.code, 1) << status.out;
  EXPECT_THAT(status.out, HasSubstr("task 0 (shard 1/2): 16/16 runs recorded, complete"));
  EXPECT_THAT(status.out, HasSubstr("task 1 (shard 2/2): " + std::to_string(at_cancel) +
                                    "/16 runs recorded, incomplete; job " + task + " CANCELLED"));
  EXPECT_THAT(status.out, HasSubstr("unfinished tasks: 1\n"));
  EXPECT_THAT(status.out, HasSubstr(" slurm --resubmit " + shell_quote(dir) + "\n"));

  // The local run, then the resubmission the status names.
  ASSERT_EQ(run_cli("sweep " + sweep + " --out " + local + " --jobs 2").code, 0);
  const auto again = run_cli("slurm --resubmit " + shell_quote(dir));
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_THAT(again.out, HasSubstr("(tasks 1 of 2)"));
  const Submitted second = job_ids(again.out);
  ASSERT_FALSE(second.merge_job.empty()) << again.out;
  EXPECT_EQ(wait_for_end(second.merge_job, 300), "COMPLETED")
      << read_file(dir + "/logs/merge-" + second.merge_job + ".out");
  // The resubmitted task ran only what was missing: every run of the shard once.
  EXPECT_EQ(lines_in(shard), 16u);
  std::set<std::string> ids;
  for (const json& line : raw_lines(dir + "/shards/1")) ids.insert(line["id"].get<std::string>());
  EXPECT_EQ(ids.size(), 16u);
  expect_same_results(dir, local);
  EXPECT_TRUE(fs::exists(dir + "/logs/sweep-" + second.array_job + "_1.out"));
  const auto done = run_cli("slurm --status " + shell_quote(dir));
  EXPECT_EQ(done.code, 0) << done.out;
  EXPECT_THAT(done.out, HasSubstr("2 of 2 shards complete, 32 of 32 runs recorded"));
  EXPECT_THAT(done.out, HasSubstr("merged: 32 of 32 runs"));
  // Nothing left to resubmit.
  const auto nothing = run_cli("slurm --resubmit " + shell_quote(dir));
  EXPECT_EQ(nothing.code, 0) << nothing.out;
  EXPECT_THAT(nothing.out, HasSubstr("nothing to resubmit"));
  if (!HasFailure()) {
    fs::remove_all(dir);
    fs::remove_all(local);
  }
}

}  // namespace
