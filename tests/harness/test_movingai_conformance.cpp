// Conformance of the grid and CSO planners with the MovingAI benchmark's published
// optimal lengths (N. Sturtevant, 2012) and the Euclidean any-angle optima of the arena
// queries. The maps are research-use data read from FREEWAY_MOVINGAI_DIR, never copied.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "freeway/harness/movingai.hpp"

namespace {

std::string data_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env && *env) return env;
  return FREEWAY_MOVINGAI_DIR;
}

bool have(const std::string& file) {
  return std::filesystem::exists(data_dir() + "/" + file);
}

freeway::harness::MovingAISummary run(const std::string& map, const std::string& method) {
  freeway::harness::MovingAICommand cmd;
  cmd.map_path = data_dir() + "/" + map;
  cmd.scen_path = cmd.map_path + ".scen";
  cmd.method = method;
  return freeway::harness::run_movingai(cmd);
}

struct AnyAngle {
  int sx, sy, gx, gy;
  double octile, anyangle;
  int double_corner;
};

std::vector<AnyAngle> read_anyangle() {
  std::ifstream f(data_dir() + "/arena.anyangle.csv");
  std::string line;
  std::getline(f, line);  // header
  std::vector<AnyAngle> rows;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream in(line);
    int id;
    AnyAngle a;
    in >> id >> a.sx >> a.sy >> a.gx >> a.gy >> a.octile >> a.anyangle >> a.double_corner;
    rows.push_back(a);
  }
  return rows;
}

}  // namespace

TEST(MovingAIBatch, GridRunMatchesEveryArenaQueryAndReportsTimings) {
  if (!have("arena.map")) GTEST_SKIP() << "MovingAI data not found in " << data_dir();
  auto s = run("arena.map", "grid");
  ASSERT_GT(s.results.size(), 0u);
  EXPECT_EQ(s.matches, s.results.size());
  for (const auto& r : s.results) EXPECT_TRUE(r.match) << "query " << r.id << ": " << r.length;
  EXPECT_GT(s.mean_us, 0.0);
}

TEST(CsoConformance, ArenaMatchesTheAnyAngleOptimaTo1e6) {
  if (!have("arena.map") || !have("arena.anyangle.csv")) GTEST_SKIP() << "no arena data";
  auto s = run("arena.map", "cso");
  const auto expected = read_anyangle();
  ASSERT_EQ(expected.size(), s.results.size());
  std::size_t within = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& r = s.results[i];
    ASSERT_EQ(r.sx, expected[i].sx);
    ASSERT_EQ(r.gy, expected[i].gy);
    EXPECT_NEAR(r.length, expected[i].anyangle, 1e-6)
        << "query " << i << " (" << r.sx << "," << r.sy << ")->(" << r.gx << "," << r.gy << "), double corner endpoint "
        << expected[i].double_corner;
    within += std::abs(r.length - expected[i].anyangle) <= 1e-6;
  }
  EXPECT_EQ(within, expected.size());
}

class CsoBounds : public ::testing::TestWithParam<const char*> {};

TEST_P(CsoBounds, LengthsLieBetweenStraightLineAndOctileOptimum) {
  const std::string map = GetParam();
  if (!have(map)) GTEST_SKIP() << "MovingAI data not found in " << data_dir();
  auto s = run(map, "cso");
  for (const auto& r : s.results) {
    ASSERT_GE(r.length, 0) << map << " query " << r.id << " found no path";
    EXPECT_LE(r.length, r.expected + r.tolerance + 1e-9) << map << " query " << r.id;
    EXPECT_GE(r.length, std::hypot(r.gx - r.sx, r.gy - r.sy) - 1e-9) << map << " query " << r.id;
  }
}

INSTANTIATE_TEST_SUITE_P(MovingAI, CsoBounds, ::testing::Values("AR0011SR.map", "16room_000.map"));
