// The CSO planner's point-to-point query (VisibilityRoadmap::shortest_path through
// CsoSpace::query: bounded sweeps, connections tested when taken, landmark heuristic)
// against the reference query (query_all_connections: every connection of the start and
// of the goal from unbounded sweeps, each tested exactly, then the search family's A*) on
// every query of the bundled MovingAI maps' .scen files (arena, AR0011SR, 16room_000;
// corner points, a point robot, margin 0, as `freeway movingai --method cso`): the same
// status and the same length to 1e-9, the returned path as long as the length it states
// and each of its segments free; and the roadmap's query against the same query with every
// round sweeping from nothing (shortest_path_fresh_rounds, the query before later rounds
// resumed the earlier sweeps): the same points and the same expansion count. The maps are
// read from FREEWAY_MOVINGAI_DIR.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;
namespace fs = freeway::scenarios;

namespace {

std::string data_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env && *env) return env;
  return FREEWAY_MOVINGAI_DIR;
}

class CsoMovingAiQueries : public ::testing::TestWithParam<const char*> {};

TEST_P(CsoMovingAiQueries, MatchTheReferenceQueryOnEveryScenLine) {
  const std::string map_path = data_dir() + "/" + GetParam() + ".map";
  if (!std::filesystem::exists(map_path) || !std::filesystem::exists(map_path + ".scen"))
    GTEST_SKIP() << "MovingAI data not found in " << data_dir();
  const fs::GridMap map = fs::read_movingai_map(map_path);
  const std::vector<fs::MovingAIQuery> queries = fs::read_movingai_scen(map_path + ".scen");
  ASSERT_FALSE(queries.empty());
  const fp::CsoSpace space(fs::movingai_scenario(map, "movingai"), 0.0, 0.0);
  std::size_t checked = 0;
  for (const fs::MovingAIQuery& q : queries) {
    const fw::Vec2 s{static_cast<double>(q.sx), static_cast<double>(q.sy)};
    const fw::Vec2 g{static_cast<double>(q.gx), static_cast<double>(q.gy)};
    const fp::CsoQueryResult fast = space.query(s, g, fp::SearchAlgorithm::astar);
    const fp::CsoQueryResult ref = fp::query_all_connections(space, s, g, fp::SearchAlgorithm::astar);
    const fp::RoadmapPath resumed = space.roadmap().shortest_path(s, g);
    const fp::RoadmapPath fresh = fp::shortest_path_fresh_rounds(space.roadmap(), s, g);
    ASSERT_EQ(resumed.found, fresh.found) << GetParam() << " line " << q.line;
    EXPECT_EQ(resumed.points, fresh.points) << GetParam() << " line " << q.line;
    EXPECT_EQ(resumed.length, fresh.length) << GetParam() << " line " << q.line;
    EXPECT_EQ(resumed.expanded, fresh.expanded) << GetParam() << " line " << q.line;
    EXPECT_EQ(resumed.connections, fresh.connections) << GetParam() << " line " << q.line;
    ASSERT_EQ(fast.status, ref.status) << GetParam() << " line " << q.line;
    if (ref.status != fw::PlanStatus::found) continue;
    ASSERT_NEAR(fast.length, ref.length, 1e-9 * std::max(1.0, ref.length)) << GetParam() << " line " << q.line;
    ASSERT_GE(fast.path.size(), 2u);
    EXPECT_EQ(fast.path.front(), s);
    EXPECT_EQ(fast.path.back(), g);
    double L = 0;
    for (std::size_t i = 0; i + 1 < fast.path.size(); ++i) {
      L += fw::distance(fast.path[i], fast.path[i + 1]);
      ASSERT_TRUE(space.roadmap().segment_free(fast.path[i], fast.path[i + 1]))
          << GetParam() << " line " << q.line << " segment " << i;
    }
    EXPECT_NEAR(L, fast.length, 1e-9 * std::max(1.0, L)) << GetParam() << " line " << q.line;
    ++checked;
  }
  EXPECT_GT(checked, queries.size() / 2);
}

// The roadmap swept on demand (LazyVisibilityRoadmap, the rotation mode's guide) on the
// same maps, every fourth query: the status and length of the eager roadmap's query, each
// segment free; and, every sixteenth, the same points from a second one that answered
// those queries in the opposite order (what earlier searches swept does not matter).
TEST_P(CsoMovingAiQueries, RoadmapSweptOnDemandGivesTheSameLengths) {
  const std::string map_path = data_dir() + "/" + GetParam() + ".map";
  if (!std::filesystem::exists(map_path) || !std::filesystem::exists(map_path + ".scen"))
    GTEST_SKIP() << "MovingAI data not found in " << data_dir();
  const fs::GridMap map = fs::read_movingai_map(map_path);
  const std::vector<fs::MovingAIQuery> queries = fs::read_movingai_scen(map_path + ".scen");
  const fw::Scenario world = fs::movingai_scenario(map, "movingai");
  const fp::CsoSpace space(world, 0.0, 0.0);
  const fp::LazyVisibilityRoadmap lazy(fp::c_obstacle_region(world, 0.0, 0.0));
  const fp::LazyVisibilityRoadmap reversed(fp::c_obstacle_region(world, 0.0, 0.0));
  ASSERT_EQ(lazy.node_count(), space.roadmap().node_count());
  auto point = [](int x, int y) { return fw::Vec2{static_cast<double>(x), static_cast<double>(y)}; };
  std::vector<std::size_t> twice;
  std::vector<fp::RoadmapPath> first;
  std::size_t found = 0;
  for (std::size_t i = 0; i < queries.size(); i += 4) {
    const fs::MovingAIQuery& q = queries[i];
    const fw::Vec2 s = point(q.sx, q.sy), g = point(q.gx, q.gy);
    if (s == g || !space.roadmap().is_free(s) || !space.roadmap().is_free(g)) continue;
    const fp::RoadmapPath want = space.roadmap().shortest_path(s, g);
    const fp::RoadmapPath got = lazy.shortest_path(s, g);
    ASSERT_EQ(got.found, want.found) << GetParam() << " line " << q.line;
    if (!want.found) continue;
    ++found;
    ASSERT_NEAR(got.length, want.length, 1e-9 * std::max(1.0, want.length)) << GetParam() << " line " << q.line;
    ASSERT_GE(got.points.size(), 2u);
    EXPECT_EQ(got.points.front(), s);
    EXPECT_EQ(got.points.back(), g);
    for (std::size_t k = 0; k + 1 < got.points.size(); ++k)
      ASSERT_TRUE(space.roadmap().segment_free(got.points[k], got.points[k + 1])) << GetParam() << " line " << q.line;
    if (i % 16 == 0) {
      twice.push_back(i);
      first.push_back(got);
    }
  }
  EXPECT_GT(found, queries.size() / 8);
  for (std::size_t k = twice.size(); k-- > 0;) {
    const fs::MovingAIQuery& q = queries[twice[k]];
    const fp::RoadmapPath again = reversed.shortest_path(point(q.sx, q.sy), point(q.gx, q.gy));
    EXPECT_EQ(again.points, first[k].points) << GetParam() << " line " << q.line;
    EXPECT_EQ(again.length, first[k].length) << GetParam() << " line " << q.line;
  }
}

INSTANTIATE_TEST_SUITE_P(MovingAI, CsoMovingAiQueries, ::testing::Values("arena", "AR0011SR", "16room_000"));

}  // namespace
