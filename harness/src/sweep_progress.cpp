// Progress of a sweep on stderr: a bar on a terminal, else a line now and then.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "sweep_detail.hpp"

namespace freeway::harness::detail {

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

Progress::Progress(std::ostream& err, SweepCommand::Progress mode, std::size_t total, std::size_t already)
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

void Progress::show(const Counts& c, bool final) {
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

void count(Counts& c, const RunRecord& rec) {
  ++c.done;
  if (!rec.ok()) {
    ++c.errors;
  } else if (rec.verdict == "pass") {
    ++c.pass;
  } else {
    ++c.fail;
  }
}

}  // namespace freeway::harness::detail
