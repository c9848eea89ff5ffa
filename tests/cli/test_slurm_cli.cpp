// `freeway slurm` without a cluster: the scripts it writes (read, and run by bash as an
// array task would run them), the folder layout, --status from the shard folders, and
// bad input. The cluster itself is tests/slurm/.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support_cli.hpp"

namespace {

namespace fs = std::filesystem;
using freeway::testing::run;
using ::testing::HasSubstr;
using ::testing::Not;

std::string demo_sweep() {
  return std::string(FREEWAY_SCENARIO_DIR) + "/../sweeps/demo.json";
}
/// Six quick runs (tests/slurm/tiny.json).
std::string tiny_sweep() {
  return std::string(FREEWAY_FIXTURE_DIR) + "/../slurm/tiny.json";
}

/// A fresh folder under the temporary directory; `name` may hold characters a shell
/// would split or expand.
std::string fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("freeway-slurm-cli-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  return p.string();
}

std::string read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A shell command line of the test's own (not the freeway executable's arguments).
freeway::testing::Result sh(const std::string& command) {
  freeway::testing::Result r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// One word for the shell that runs the tests' command lines.
std::string q(const std::string& s) {
  std::string t = "'";
  for (char c : s) t += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return t + "'";
}

TEST(SlurmCli, DryRunWritesReadableScriptsAndSubmitsNothing) {
  const std::string dir = fresh("dry");
  const auto r = run("slurm " + demo_sweep() + " --out " + dir +
                     " --tasks 4 --time 00:10:00 --partition debug --mem 2G --cpus-per-task 2"
                     " --sbatch-arg=--account=proj --sbatch-arg=--qos=short --dry-run");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("sweep demo: 92 runs in 4 array tasks"));
  EXPECT_THAT(r.out, HasSubstr("would submit the array (tasks 0-3), then the merge after it:\n  sbatch --parsable "
                               "--account=proj --qos=short " +
                               dir +
                               "/sweep.sbatch\n  sbatch --parsable --dependency=afterany:ARRAY_JOB "
                               "--account=proj --qos=short " +
                               dir + "/merge.sbatch\n"));
  const std::string array = read(dir + "/sweep.sbatch");
  EXPECT_EQ(array.rfind("#!/bin/bash\n", 0), 0u);
  for (const std::string& line : std::vector<std::string>{
           "#SBATCH --job-name=freeway-demo\n", "#SBATCH --array=0-3\n", "#SBATCH --cpus-per-task=2\n",
           "#SBATCH --partition=debug\n", "#SBATCH --time=00:10:00\n", "#SBATCH --mem=2G\n",
           std::string("#SBATCH --output=") + dir + "/logs/sweep-%A_%a.out\n", std::string("dir=") + dir + "\n",
           std::string("exec \"$freeway\" sweep \"$sweep\" --shard \"$((task + 1))/4\" --out \"$dir/shards/$task\" "
                       "--resume --jobs 2\n")}) {
    EXPECT_THAT(array, HasSubstr(line));
  }
  EXPECT_THAT(array, HasSubstr("sweep=" + fs::weakly_canonical(demo_sweep()).string() + "\n"));
  const std::string merge = read(dir + "/merge.sbatch");
  for (const std::string& line : std::vector<std::string>{
           "#SBATCH --job-name=freeway-demo-merge\n", "#SBATCH --cpus-per-task=1\n", "#SBATCH --time=00:10:00\n",
           std::string("#SBATCH --output=") + dir + "/logs/merge-%j.out\n",
           std::string("for ((i = 0; i < 4; i++)); do shards+=(\"$dir/shards/$i\"); done\n"),
           std::string("\"$freeway\" merge \"${shards[@]}\" --out \"$dir\"\n"),
           std::string("exec \"$freeway\" slurm --status \"$dir\"\n")}) {
    EXPECT_THAT(merge, HasSubstr(line));
  }
  EXPECT_THAT(merge, Not(HasSubstr("--array")));
  for (int t = 0; t < 4; ++t) EXPECT_TRUE(fs::exists(dir + "/shards/" + std::to_string(t) + "/results.jsonl"));
  EXPECT_TRUE(fs::is_directory(dir + "/logs"));
  const nlohmann::json job = nlohmann::json::parse(read(dir + "/slurm.json"));
  EXPECT_EQ(job["format"], "freeway/slurm@1");
  EXPECT_EQ(job["runs"], 92);
  EXPECT_EQ(job["tasks"], 4);
  EXPECT_EQ(job["sbatch_args"], nlohmann::json::array({"--account=proj", "--qos=short"}));
  EXPECT_EQ(job["submissions"], nlohmann::json::array());

  const auto status = run("slurm --status " + dir);
  EXPECT_EQ(status.code, 1) << status.out;
  EXPECT_THAT(status.out, HasSubstr("92 runs in 4 shards; not submitted yet"));
  EXPECT_THAT(status.out, HasSubstr("task 1 (shard 2/4): 0/23 runs recorded, incomplete; not submitted"));
  EXPECT_THAT(status.out, HasSubstr("unfinished tasks: 0-3\n"));
  // --resubmit of a folder never submitted submits every task.
  const auto again = run("slurm --resubmit " + dir + " --dry-run");
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_THAT(again.out, HasSubstr("sbatch --parsable --array=0-3 --account=proj --qos=short " + dir));
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(SlurmCli, TheScriptsRunUnderBashWithAFolderThatNeedsQuoting) {
  const std::string dir = fresh("it's a $HOME `dir`");
  const auto r = run("slurm " + tiny_sweep() + " --out " + q(dir) + " --tasks 3 --dry-run");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string array = read(dir + "/sweep.sbatch");
  // The #SBATCH value is in sbatch's double quotes (a space would split it); the shell
  // lines quote in the shell's way.
  EXPECT_THAT(array, HasSubstr("#SBATCH \"--output=" + dir + "/logs/sweep-%A_%a.out\"\n"));
  EXPECT_THAT(array, HasSubstr("dir=" + q(dir) + "\n"));
  EXPECT_THAT(q(dir), HasSubstr("it'\\''s a $HOME `dir`'"));
  // Array task 2 as Slurm would start it: shard 3/3 of the 6 runs, 2 of them.
  const auto task = sh("env SLURM_ARRAY_TASK_ID=2 bash " + q(dir + "/sweep.sbatch"));
  ASSERT_EQ(task.code, 0) << task.out;
  EXPECT_THAT(task.out, HasSubstr("2 runs (shard 3/3 of 6)"));
  const auto status = run("slurm --status " + q(dir));
  EXPECT_EQ(status.code, 1) << status.out;
  EXPECT_THAT(status.out, HasSubstr("task 2 (shard 3/3): 2/2 runs recorded, complete"));
  EXPECT_THAT(status.out, HasSubstr("task 0 (shard 1/3): 0/2 runs recorded, incomplete"));
  EXPECT_THAT(status.out, HasSubstr("unfinished tasks: 0-1\n"));
  // The merge job's script merges what there is and ends with the status: incomplete.
  const auto merge = sh("bash " + q(dir + "/merge.sbatch"));
  EXPECT_EQ(merge.code, 1) << merge.out;
  EXPECT_THAT(merge.out, HasSubstr("merged 3 folders: 2 runs of 6"));
  EXPECT_THAT(merge.out, HasSubstr("1 of 3 shards complete, 2 of 6 runs recorded"));
  EXPECT_TRUE(fs::exists(dir + "/report.html"));
  // The other two tasks; then every shard is complete but the merge is not: --resubmit
  // offers the merge alone, which then merges everything and ends complete.
  for (const char* t : {"0", "1"}) {
    const auto rest = sh(std::string("env SLURM_ARRAY_TASK_ID=") + t + " bash " + q(dir + "/sweep.sbatch"));
    ASSERT_EQ(rest.code, 0) << rest.out;
  }
  const auto only_merge = run("slurm --resubmit " + q(dir) + " --dry-run");
  EXPECT_EQ(only_merge.code, 0) << only_merge.out;
  EXPECT_THAT(only_merge.out, HasSubstr("would submit the merge:\n  sbatch --parsable " + q(dir + "/merge.sbatch")));
  const auto full = sh("bash " + q(dir + "/merge.sbatch"));
  EXPECT_EQ(full.code, 0) << full.out;
  EXPECT_THAT(full.out, HasSubstr("merged 3 folders: 6 runs of 6"));
  EXPECT_THAT(full.out, HasSubstr("3 of 3 shards complete, 6 of 6 runs recorded"));
  EXPECT_THAT(run("slurm --resubmit " + q(dir)).out, HasSubstr("nothing to resubmit"));
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(SlurmCli, WithoutSbatchTheSubmissionFailsWithTheReason) {
  const std::string dir = fresh("no-sbatch");
  const auto r = sh("env PATH=/nonexistent " + std::string(FREEWAY_BINARY) + " slurm " + tiny_sweep() + " --out " +
                    dir + " --tasks 2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("cannot run sbatch"));
  EXPECT_EQ(nlohmann::json::parse(read(dir + "/slurm.json"))["submissions"], nlohmann::json::array());
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(SlurmCli, BadInputExitsWith2AndSaysWhy) {
  const std::string dir = fresh("bad");
  const std::string base = "slurm " + tiny_sweep() + " --out " + dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {base + " --tasks 2 --time ten --dry-run", "--time: expected a Slurm time"},
      {base + " --tasks 2 --partition 'a b' --dry-run", "--partition: expected partition names"},
      {base + " --tasks 2 --mem lots --dry-run", "--mem: expected a size"},
      {base + " --tasks 2 --sbatch-arg=account --dry-run", "--sbatch-arg: expected an sbatch option"},
      {base + " --tasks 7 --dry-run", "--tasks must be between 1 and the sweep's 6 runs, got 7"},
      {base + " --tasks 0 --dry-run", "--tasks"},
      {base + " --dry-run", "give SWEEP.json --out DIR --tasks N"},
      {"slurm " + dir + "/none.json --out " + dir + " --tasks 2 --dry-run", "none.json"},
      {"slurm --status " + dir + " --tasks 2", "--status DIR and --resubmit DIR [--dry-run] take no other option"},
      {"slurm --status " + dir + "/nowhere", "slurm.json: no such file"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(message)) << args;
  }
  EXPECT_FALSE(fs::exists(dir + "/slurm.json"));
  // A slurm.json that is not one: the file, the JSON pointer and the reason.
  ASSERT_EQ(run(base + " --tasks 2 --dry-run").code, 0);
  std::string job = read(dir + "/slurm.json");
  job.replace(job.find("\"tasks\": 2"), 10, "\"tasks\": \"2\"");
  std::ofstream(dir + "/slurm.json") << job;
  const auto broken = run("slurm --status " + dir);
  EXPECT_EQ(broken.code, 2) << broken.out;
  EXPECT_THAT(broken.out, HasSubstr(dir + "/slurm.json: /tasks: expected number, got string"));
  std::ofstream(dir + "/slurm.json") << "{\"format\": ";
  EXPECT_THAT(run("slurm --status " + dir).out, HasSubstr(dir + "/slurm.json: not JSON"));
  // A folder already submitted is not submitted again.
  ASSERT_EQ(run("slurm " + tiny_sweep() + " --out " + dir + "/again --tasks 2 --dry-run").code, 0);
  job = read(dir + "/again/slurm.json");
  job.replace(job.find("\"submissions\": []"), 17,
              R"("submissions": [{"array_job": "7", "tasks": [0, 1], "merge_job": "8", "submitted": "x"}])");
  std::ofstream(dir + "/again/slurm.json") << job;
  const auto twice = run(base + "/again --tasks 2");
  EXPECT_EQ(twice.code, 2) << twice.out;
  EXPECT_THAT(twice.out, HasSubstr("already holds a submitted sweep"));
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
