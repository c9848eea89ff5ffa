#pragma once
/// `freeway movingai MAP.map SCEN.scen --method grid|cso`: every query of a MovingAI
/// scenario file against its published optimum, preprocessing once per map.

#include <iosfwd>
#include <string>
#include <vector>

namespace freeway::harness {

struct MovingAICommand {
  std::string map_path;
  std::string scen_path;
  std::string method = "grid";  ///< "grid" (cells, octile optimum) or "cso" (corner points)
  std::size_t limit = 0;        ///< first N queries only; 0 = all
  std::string output;           ///< CSV path; "" writes to `out`
};

/// One query's outcome.
struct MovingAIResult {
  std::size_t id = 0;  ///< 0-based query index in the .scen file
  int sx = 0, sy = 0, gx = 0, gy = 0;
  double expected = 0;   ///< the file's optimal (octile) length, cells
  double tolerance = 0;  ///< half a unit of the file's last printed digit
  double length = 0;     ///< our length, cells; -1 when no path was found
  double abs_error = 0;  ///< |length - expected|
  bool match = false;    ///< grid: within tolerance; cso: length <= expected + 1e-9
  double time_us = 0;    ///< query time, microseconds
  std::size_t expanded = 0;
};

struct MovingAISummary {
  std::vector<MovingAIResult> results;
  double preprocess_ms = 0;
  double mean_us = 0, p99_us = 0;
  std::size_t matches = 0;
};

/// Runs the queries; throws scenarios::InputError on a bad map or scenario file and
/// std::invalid_argument on an unknown method.
MovingAISummary run_movingai(const MovingAICommand& cmd);

/// The command: CSV (id,sx,sy,gx,gy,expected,length,abs_error,time_us,expanded) and a
/// summary line on `err`. Exit 0 when every query matches, 1 otherwise, 2 on bad input.
int movingai(const MovingAICommand& cmd, std::ostream& out, std::ostream& err);

}  // namespace freeway::harness
