#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"

using namespace freeway;
using namespace freeway::scenarios;

namespace {

std::vector<InputIssue> issues_of_map(const std::string& text) {
  try {
    parse_movingai_map(text, "test.map");
  } catch (const InputError& e) {
    return e.issues();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return {};
}

std::vector<InputIssue> issues_of_scen(const std::string& text) {
  try {
    parse_movingai_scen(text, "test.scen");
  } catch (const InputError& e) {
    return e.issues();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return {};
}

void expect_issue(const std::vector<InputIssue>& issues, int line, const std::string& text) {
  for (const auto& i : issues)
    if (i.line == line && i.message.find(text) != std::string::npos) {
      EXPECT_FALSE(i.file.empty());
      EXPECT_GE(i.column, 1);
      return;
    }
  std::string all;
  for (const auto& i : issues) all += "  " + i.to_string() + "\n";
  ADD_FAILURE() << "no issue on line " << line << " containing \"" << text << "\"; issues:\n" << all;
}

std::filesystem::path movingai_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env != nullptr && *env != '\0') return env;
  return FREEWAY_MOVINGAI_DIR;
}

/// Which rectangle covers each cell (-1: none, -2: more than one).
std::vector<int> coverage(const GridMap& m, const std::vector<Polygon>& rects, double cell) {
  std::vector<int> owner(static_cast<std::size_t>(m.width * m.height), -1);
  for (std::size_t r = 0; r < rects.size(); ++r) {
    const Polygon& p = rects[r];
    EXPECT_EQ(p.size(), 4u);
    EXPECT_GT(signed_area(p), 0.0);  // counter-clockwise
    const int x0 = static_cast<int>(std::lround(p[0].x / cell)), y0 = static_cast<int>(std::lround(p[0].y / cell));
    const int x1 = static_cast<int>(std::lround(p[2].x / cell)), y1 = static_cast<int>(std::lround(p[2].y / cell));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        int& o = owner[static_cast<std::size_t>(y * m.width + x)];
        o = o == -1 ? static_cast<int>(r) : -2;
      }
  }
  return owner;
}

}  // namespace

TEST(MovingAIMap, ParsesHeaderAndRows) {
  const GridMap m = parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n.@G\nTSW\n", "x.map");
  EXPECT_EQ(m.width, 3);
  EXPECT_EQ(m.height, 2);
  EXPECT_TRUE(m.is_passable(0, 0));
  EXPECT_FALSE(m.is_passable(1, 0));
  EXPECT_TRUE(m.is_passable(2, 0));
  EXPECT_FALSE(m.is_passable(0, 1));
  EXPECT_TRUE(m.is_passable(1, 1));
  EXPECT_FALSE(m.is_passable(2, 1));
  EXPECT_FALSE(m.is_passable(3, 0));
  EXPECT_FALSE(m.is_passable(0, -1));
  EXPECT_EQ(m.blocked_count(), 3u);
}

TEST(MovingAIMap, AcceptsCrlfWidthFirstAndNoFinalNewline) {
  const GridMap m = parse_movingai_map("type octile\r\nwidth 2\r\nheight 1\r\nmap\r\n.@", "x.map");
  EXPECT_EQ(m.width, 2);
  EXPECT_EQ(m.height, 1);
  EXPECT_TRUE(m.is_passable(0, 0));
  EXPECT_FALSE(m.is_passable(1, 0));
  EXPECT_NO_THROW(parse_movingai_map("type octile\nheight 1\nwidth 1\nmap\n.\n\n  \n", "x.map"));
}

TEST(MovingAIMap, ReportsEveryMalformedLine) {
  expect_issue(issues_of_map("type grid\nheight 1\nwidth 1\nmap\n.\n"), 1, "type octile");
  expect_issue(issues_of_map("type octile\nheight x\nwidth 1\nmap\n.\n"), 2, "bad height");
  expect_issue(issues_of_map("type octile\nheight 1\nwidth -3\nmap\n.\n"), 3, "bad width");
  expect_issue(issues_of_map("type octile\nheight 1\nwidth 1.5\nmap\n.\n"), 3, "bad width");
  expect_issue(issues_of_map("type octile\nheight 1\nheight 1\nmap\n.\n"), 3, "given twice");
  expect_issue(issues_of_map("type octile\nheight 1\nlength 1\nmap\n.\n"), 3, "width");
  expect_issue(issues_of_map("type octile\nheight 1\nwidth 1\nmaps\n.\n"), 4, "\"map\"");
  // Rows: one too short, one too long; both reported.
  auto issues = issues_of_map("type octile\nheight 3\nwidth 3\nmap\n...\n..\n....\n");
  expect_issue(issues, 6, "row 1 has 2 characters, expected 3");
  expect_issue(issues, 7, "row 2 has 4 characters, expected 3");
  EXPECT_EQ(issues.size(), 2u);
  expect_issue(issues_of_map("type octile\nheight 3\nwidth 1\nmap\n.\n.\n"), 7, "expected 3 map rows, found 2");
  expect_issue(issues_of_map("type octile\nheight 1\nwidth 1\nmap\n.\n.\n"), 6, "unexpected text");
  expect_issue(issues_of_map(""), 1, "type octile");
  // Several header problems at once.
  issues = issues_of_map("type hex\nheight 0\nwidth 2\nmap\n..\n");
  expect_issue(issues, 1, "type octile");
  expect_issue(issues, 2, "bad height");
}

TEST(MovingAIMap, MissingFileIsAnInputError) {
  try {
    read_movingai_map("/nonexistent/folder/none.map");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].file, "/nonexistent/folder/none.map");
    EXPECT_NE(e.issues()[0].message.find("cannot read file"), std::string::npos);
  }
}

TEST(MovingAIScen, ParsesQueries) {
  const auto q = parse_movingai_scen(
      "version 1\n0\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1\n"
      "\n"
      "3 maps/x.map 512 512 210 395 87 201 244.95\n",
      "x.scen");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].bucket, 0);
  EXPECT_EQ(q[0].map, "maps/dao/arena.map");
  EXPECT_EQ(q[0].map_width, 49);
  EXPECT_EQ(q[0].sx, 1);
  EXPECT_EQ(q[0].sy, 11);
  EXPECT_EQ(q[0].gx, 1);
  EXPECT_EQ(q[0].gy, 12);
  EXPECT_DOUBLE_EQ(q[0].optimal_length, 1.0);
  EXPECT_DOUBLE_EQ(q[0].optimal_tolerance, 0.5);
  EXPECT_EQ(q[0].line, 2);
  EXPECT_EQ(q[1].line, 4);
  EXPECT_DOUBLE_EQ(q[1].optimal_length, 244.95);
  EXPECT_DOUBLE_EQ(q[1].optimal_tolerance, 0.005);
  EXPECT_EQ(parse_movingai_scen("version 1.0\r\n", "x.scen").size(), 0u);
}

TEST(MovingAIScen, ReportsEveryMalformedLine) {
  expect_issue(issues_of_scen("version 2\n"), 1, "version 1");
  expect_issue(issues_of_scen("0 m 4 4 0 0 1 1 1\n"), 1, "version 1");
  auto issues = issues_of_scen(
      "version 1\n"
      "0 m 4 4 0 0 1 1\n"            // 8 fields
      "0 m 4 4 0 x 1 1 1.4\n"        // bad start y
      "0 m 4 4 0 0 1 1 1.4.2\n"      // bad length
      "0 m 4 4 0 0 4 1 3\n"          // goal outside
      "0 m 4 4 0 0 1 1 -2\n"         // negative length
      "0 m 4 4 0 0 1 1 1.41421\n");  // fine
  expect_issue(issues, 2, "expected 9 fields");
  expect_issue(issues, 3, "bad start y");
  expect_issue(issues, 4, "bad optimal length");
  expect_issue(issues, 5, "goal cell (4, 1) is outside");
  expect_issue(issues, 6, "bad optimal length");
  EXPECT_EQ(issues.size(), 5u);
  // The column points at the offending field.
  for (const auto& i : issues)
    if (i.line == 3) {
      EXPECT_EQ(i.column, 11);
      EXPECT_EQ(i.file, "test.scen");
      EXPECT_EQ(i.to_string().rfind("test.scen:3:11: ", 0), 0u) << i.to_string();
    }
}

TEST(MovingAIScen, PrintedPrecision) {
  EXPECT_DOUBLE_EQ(printed_precision("6"), 0.5);
  EXPECT_DOUBLE_EQ(printed_precision("3.41421"), 0.000005);
  EXPECT_DOUBLE_EQ(printed_precision("446.00"), 0.005);
  EXPECT_DOUBLE_EQ(printed_precision("1.5e2"), 5.0);
  EXPECT_DOUBLE_EQ(printed_precision("12.e-1"), 0.05);
  EXPECT_DOUBLE_EQ(printed_precision("x"), 0.5);
}

TEST(BlockedCellsAsPolygons, CoversExactlyTheBlockedCells) {
  // #.##
  // #.##
  // ####
  // ..#.
  const GridMap m = parse_movingai_map("type octile\nheight 4\nwidth 4\nmap\n#.##\n#.##\n####\n..#.\n", "x.map");
  const auto rects = blocked_cells_as_polygons(m, 0.5);
  const auto owner = coverage(m, rects, 0.5);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const int o = owner[static_cast<std::size_t>(y * 4 + x)];
      if (m.is_passable(x, y)) {
        EXPECT_EQ(o, -1) << x << "," << y;
      } else {
        EXPECT_GE(o, 0) << x << "," << y;
      }
    }
  // Row runs: [0,1) and [2,4) in rows 0-1 merge vertically; row 2 is one run; row 3 one.
  ASSERT_EQ(rects.size(), 4u);
  EXPECT_EQ(rects[0], (Polygon{{{0, 0}, {0.5, 0}, {0.5, 1}, {0, 1}}}));
  EXPECT_EQ(rects[1], (Polygon{{{1, 0}, {2, 0}, {2, 1}, {1, 1}}}));
  EXPECT_EQ(rects[2], (Polygon{{{0, 1}, {2, 1}, {2, 1.5}, {0, 1.5}}}));
  EXPECT_EQ(rects[3], (Polygon{{{1, 1.5}, {1.5, 1.5}, {1.5, 2}, {1, 2}}}));
  // An all-free map has none.
  EXPECT_TRUE(
      blocked_cells_as_polygons(parse_movingai_map("type octile\nheight 1\nwidth 2\nmap\n..\n", "x"), 1.0).empty());
}

TEST(BlockedCellsAsPolygons, FewPolygonsOnTheBenchmarkMaps) {
  const std::filesystem::path dir = movingai_dir();
  int maps = 0;
  for (const char* name : {"arena", "AR0011SR", "16room_000"}) {
    const std::filesystem::path path = dir / (std::string(name) + ".map");
    if (!std::filesystem::is_regular_file(path)) continue;
    ++maps;
    const GridMap m = read_movingai_map(path.string());
    const auto rects = blocked_cells_as_polygons(m, 1.0);
    const auto owner = coverage(m, rects, 1.0);
    std::size_t covered = 0;
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        const int o = owner[static_cast<std::size_t>(y * m.width + x)];
        ASSERT_NE(o, -2) << name << " cell " << x << "," << y << " covered twice";
        ASSERT_EQ(o >= 0, !m.is_passable(x, y)) << name << " cell " << x << "," << y;
        covered += o >= 0;
      }
    EXPECT_EQ(covered, m.blocked_count());
    const double reduction = double(m.blocked_count()) / double(rects.size());
    std::cout << "[ MovingAI ] " << name << ": " << m.blocked_count() << " blocked cells -> " << rects.size()
              << " rectangles (" << reduction << "x fewer)\n";
    // At least five times fewer polygons than blocked cells on these maps.
    EXPECT_GE(reduction, 5.0) << name;
  }
  if (maps == 0) GTEST_SKIP() << "MovingAI data not found in " << dir;
}
