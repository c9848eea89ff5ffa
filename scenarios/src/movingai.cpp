// MovingAI `.map` and `.scen` readers, and blocked cells as rectangles.

#include "freeway/scenarios/movingai.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "freeway/scenarios/load.hpp"

namespace freeway::scenarios {

namespace {

constexpr int kMaxSide = 1 << 16;
constexpr long long kMaxCells = 1LL << 28;

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

/// The lines of a text, without their '\n' or "\r\n" ends.
std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (end == text.size() && line.empty()) break;  // no line after the final '\n'
    lines.push_back(line);
    begin = end + 1;
  }
  return lines;
}

std::vector<Token> split_fields(std::string_view line) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    out.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return out;
}

bool blank(std::string_view line) {
  return std::all_of(line.begin(), line.end(), [](char c) { return c == ' ' || c == '\t'; });
}

std::optional<long long> parse_int(std::string_view s) {
  long long v = 0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || s.empty()) return std::nullopt;
  return v;
}

std::optional<double> parse_double(std::string_view s) {
  double v = 0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || s.empty() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  if (s.size() > 40) out += "...";
  return out + "\"";
}

class Issues {
 public:
  explicit Issues(std::string file) : file_(std::move(file)) {}
  void add(int line, int column, std::string message) {
    InputIssue issue;
    issue.file = file_;
    issue.message = std::move(message);
    issue.line = line;
    issue.column = column;
    issues_.push_back(std::move(issue));
  }
  bool empty() const { return issues_.empty(); }
  [[noreturn]] void raise() { throw InputError(std::move(issues_)); }
  void raise_if_any() {
    if (!issues_.empty()) raise();
  }

 private:
  std::string file_;
  std::vector<InputIssue> issues_;
};

std::string read_file(const std::string& path) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  if (in) ss << in.rdbuf();
  if (!in || in.bad()) {
    const int err = errno != 0 ? errno : EIO;
    Issues issues(path);
    issues.add(0, 0, std::string("cannot read file: ") + std::strerror(err));
    issues.raise();
  }
  return ss.str();
}

}  // namespace

std::size_t GridMap::blocked_count() const {
  return static_cast<std::size_t>(std::count(passable.begin(), passable.end(), std::uint8_t{0}));
}

double printed_precision(std::string_view token) {
  std::size_t e = token.find_first_of("eE");
  std::string_view mantissa = token.substr(0, e);
  int exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view ex = token.substr(e + 1);
    if (!ex.empty() && ex.front() == '+') ex.remove_prefix(1);
    // At most 308: "0e400" is a valid zero, and 10^400 would make its tolerance infinite.
    if (auto v = parse_int(ex)) exponent = static_cast<int>(std::clamp<long long>(*v, -400, 308));
  }
  const std::size_t dot = mantissa.find('.');
  int decimals = 0;
  if (dot != std::string_view::npos)
    for (char c : mantissa.substr(dot + 1))
      if (c >= '0' && c <= '9') ++decimals;
  if (std::none_of(mantissa.begin(), mantissa.end(), [](char c) { return c >= '0' && c <= '9'; })) return 0.5;
  return 0.5 * std::pow(10.0, exponent - decimals);
}

GridMap parse_movingai_map(std::string_view text, const std::string& file) {
  Issues issues(file);
  const std::vector<std::string_view> lines = split_lines(text);
  auto line_at = [&](std::size_t i) { return i < lines.size() ? lines[i] : std::string_view{}; };

  // Header: type, then height and width in either order, then "map".
  {
    const auto f = split_fields(line_at(0));
    if (f.size() != 2 || f[0].text != "type" || f[1].text != "octile")
      issues.add(1, 1, "expected the header line \"type octile\", got " + quoted(line_at(0)));
  }
  long long dims[2] = {-1, -1};  // height, width
  for (std::size_t i = 1; i <= 2; ++i) {
    const int ln = static_cast<int>(i) + 1;
    const auto f = split_fields(line_at(i));
    const bool named = f.size() == 2 && (f[0].text == "height" || f[0].text == "width");
    if (!named) {
      issues.add(ln, 1, std::string("expected \"") + (i == 1 ? "height" : "width") + " N\", got " + quoted(line_at(i)));
      continue;
    }
    const int k = f[0].text == "height" ? 0 : 1;
    if (dims[k] != -1) {
      issues.add(ln, 1, "\"" + std::string(f[0].text) + "\" given twice");
      continue;
    }
    const auto v = parse_int(f[1].text);
    if (!v || *v < 1 || *v > kMaxSide) {
      issues.add(ln, f[1].column,
                 "bad " + std::string(f[0].text) + " " + quoted(f[1].text) + ": expected an integer in 1.." +
                     std::to_string(kMaxSide));
      dims[k] = -2;
      continue;
    }
    dims[k] = *v;
  }
  {
    const auto f = split_fields(line_at(3));
    if (f.size() != 1 || f[0].text != "map")
      issues.add(4, 1, "expected the header line \"map\", got " + quoted(line_at(3)));
  }
  if (dims[0] < 1 || dims[1] < 1) {
    if (issues.empty()) issues.add(3, 1, "the header must give both height and width");
    issues.raise();
  }
  if (dims[0] * dims[1] > kMaxCells) {
    issues.add(2, 1, "map too large: " + std::to_string(dims[1]) + " x " + std::to_string(dims[0]) + " cells");
    issues.raise();
  }

  GridMap map;
  map.height = static_cast<int>(dims[0]);
  map.width = static_cast<int>(dims[1]);
  map.passable.assign(static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height), 0);
  const std::size_t first_row = 4;
  for (int y = 0; y < map.height; ++y) {
    const std::size_t li = first_row + static_cast<std::size_t>(y);
    const int ln = static_cast<int>(li) + 1;
    if (li >= lines.size()) {
      issues.add(
          ln, 1,
          "expected " + std::to_string(map.height) + " map rows, found " + std::to_string(y) + " (file ends here)");
      break;
    }
    const std::string_view row = lines[li];
    if (row.size() != static_cast<std::size_t>(map.width)) {
      issues.add(ln, static_cast<int>(std::min(row.size(), static_cast<std::size_t>(map.width))) + 1,
                 "map row " + std::to_string(y) + " has " + std::to_string(row.size()) + " characters, expected " +
                     std::to_string(map.width));
      continue;
    }
    std::uint8_t* out = map.passable.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width);
    for (int x = 0; x < map.width; ++x) {
      const char c = row[static_cast<std::size_t>(x)];
      out[x] = (c == '.' || c == 'G' || c == 'S') ? 1 : 0;
    }
  }
  for (std::size_t li = first_row + static_cast<std::size_t>(map.height); li < lines.size(); ++li) {
    if (!blank(lines[li])) {
      issues.add(static_cast<int>(li) + 1, 1,
                 "unexpected text after the " + std::to_string(map.height) + " map rows: " + quoted(lines[li]));
      break;
    }
  }
  issues.raise_if_any();
  return map;
}

GridMap read_movingai_map(const std::string& path) {
  return parse_movingai_map(read_file(path), path);
}

std::vector<MovingAIQuery> parse_movingai_scen(std::string_view text, const std::string& file) {
  Issues issues(file);
  const std::vector<std::string_view> lines = split_lines(text);
  {
    const std::string_view first = lines.empty() ? std::string_view{} : lines[0];
    const auto f = split_fields(first);
    if (f.size() != 2 || f[0].text != "version" || (f[1].text != "1" && f[1].text != "1.0"))
      issues.add(1, 1, "expected \"version 1\" or \"version 1.0\", got " + quoted(first));
  }
  std::vector<MovingAIQuery> out;
  static const char* const kNames[] = {"bucket",  "map",    "width",  "height",        "start x",
                                       "start y", "goal x", "goal y", "optimal length"};
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const int ln = static_cast<int>(li) + 1;
    if (blank(lines[li])) continue;
    const auto f = split_fields(lines[li]);
    if (f.size() != 9) {
      issues.add(
          ln, 1,
          "expected 9 fields (bucket map width height sx sy gx gy optimal_length), got " + std::to_string(f.size()));
      continue;
    }
    bool ok = true;
    long long v[8] = {};
    for (int k : {0, 2, 3, 4, 5, 6, 7}) {
      const auto n = parse_int(f[k].text);
      if (!n || *n < 0 || *n > (k == 0 ? (1LL << 31) - 1 : kMaxSide)) {
        issues.add(ln, f[k].column,
                   std::string("bad ") + kNames[k] + " " + quoted(f[k].text) + ": expected a non-negative integer" +
                       (k == 0 ? std::string() : " up to " + std::to_string(kMaxSide)));
        ok = false;
        continue;
      }
      v[k] = *n;
    }
    const auto len = parse_double(f[8].text);
    if (!len || *len < 0) {
      issues.add(ln, f[8].column, "bad optimal length " + quoted(f[8].text) + ": expected a finite number >= 0");
      ok = false;
    }
    if (!ok) continue;
    if (v[2] < 1 || v[3] < 1) {
      issues.add(ln, f[v[2] < 1 ? 2 : 3].column, "map width and height must be at least 1");
      continue;
    }
    for (int k : {4, 6}) {
      if (v[k] >= v[2] || v[k + 1] >= v[3]) {
        issues.add(ln, f[v[k] >= v[2] ? k : k + 1].column,
                   std::string(k == 4 ? "start" : "goal") + " cell (" + std::to_string(v[k]) + ", " +
                       std::to_string(v[k + 1]) + ") is outside the " + std::to_string(v[2]) + " x " +
                       std::to_string(v[3]) + " map");
        ok = false;
      }
    }
    if (!ok) continue;
    MovingAIQuery q;
    q.bucket = static_cast<int>(v[0]);
    q.map = std::string(f[1].text);
    q.map_width = static_cast<int>(v[2]);
    q.map_height = static_cast<int>(v[3]);
    q.sx = static_cast<int>(v[4]);
    q.sy = static_cast<int>(v[5]);
    q.gx = static_cast<int>(v[6]);
    q.gy = static_cast<int>(v[7]);
    q.optimal_length = *len;
    q.optimal_tolerance = printed_precision(f[8].text);
    q.line = ln;
    out.push_back(std::move(q));
  }
  issues.raise_if_any();
  return out;
}

std::vector<MovingAIQuery> read_movingai_scen(const std::string& path) {
  return parse_movingai_scen(read_file(path), path);
}

std::vector<Polygon> blocked_cells_as_polygons(const GridMap& map, double cell) {
  struct Rect {
    int x0, x1, y0, y1;  // cells [x0, x1) x [y0, y1)
  };
  std::vector<Rect> done;
  std::map<std::pair<int, int>, Rect> open;  // by x extent: rectangles reaching the previous row
  for (int y = 0; y < map.height; ++y) {
    std::map<std::pair<int, int>, Rect> next;
    int x = 0;
    while (x < map.width) {
      if (map.is_passable(x, y)) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < map.width && !map.is_passable(x, y)) ++x;
      const std::pair<int, int> key{x0, x};
      auto it = open.find(key);
      if (it != open.end()) {
        Rect r = it->second;
        r.y1 = y + 1;
        next.emplace(key, r);
        open.erase(it);
      } else {
        next.emplace(key, Rect{x0, x, y, y + 1});
      }
    }
    for (const auto& [key, r] : open) done.push_back(r);
    open = std::move(next);
  }
  for (const auto& [key, r] : open) done.push_back(r);
  std::sort(done.begin(), done.end(),
            [](const Rect& a, const Rect& b) { return a.y0 != b.y0 ? a.y0 < b.y0 : a.x0 < b.x0; });
  std::vector<Polygon> out;
  out.reserve(done.size());
  for (const Rect& r : done) {
    const double x0 = r.x0 * cell, x1 = r.x1 * cell, y0 = r.y0 * cell, y1 = r.y1 * cell;
    out.push_back(Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}});
  }
  return out;
}

Scenario movingai_scenario(const GridMap& map, const std::string& name) {
  Scenario s;
  s.name = name;
  s.bounds = {{0, 0}, {double(map.width), double(map.height)}};
  std::size_t i = 0;
  for (Polygon& p : blocked_cells_as_polygons(map, 1.0)) {
    s.obstacles.push_back({"cells-" + std::to_string(i++), std::move(p), {}});
  }
  finalize(s);
  return s;
}

}  // namespace freeway::scenarios
