#pragma once
/// Resource limits for one planning request: a wall-clock time limit and a work budget
/// (graph nodes built plus search expansions). Planners call check_budget() in their
/// long loops; when the budget of the request running on this thread is spent it throws
/// BudgetExceeded, which run_planner() turns into a Plan with status `timeout`. With no
/// budget installed check_budget() only counts, so library users and tests that call a
/// planner directly are unaffected.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace freeway::planner {

/// Thrown by check_budget() when the installed budget is exhausted.
class BudgetExceeded : public std::runtime_error {
 public:
  enum class Kind { time, nodes };
  BudgetExceeded(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// Limits of one request. Zero means "no limit".
struct BudgetLimits {
  double time_limit_s = 0.0;      ///< seconds of wall-clock time from installation
  std::uint64_t node_budget = 0;  ///< graph nodes built plus nodes expanded
};

/// Installs `limits` as the budget of the current thread for its lifetime (nesting
/// restores the outer one). Not copyable.
class ScopedBudget {
 public:
  explicit ScopedBudget(const BudgetLimits& limits);
  ~ScopedBudget();
  ScopedBudget(const ScopedBudget&) = delete;
  ScopedBudget& operator=(const ScopedBudget&) = delete;

  /// Work counted so far (nodes built plus expanded).
  std::uint64_t work() const;
  /// Seconds since installation.
  double elapsed_s() const;

  struct State;  ///< the limits and counters (defined in budget.cpp)

 private:
  State* previous_;
  State* state_;
};

/// Counts `work` units (nodes built or expanded) against the current thread's budget and
/// throws BudgetExceeded when the node budget is passed or the time limit has run out.
/// The clock is read every 16 units, so a call costs a few nanoseconds.
void check_budget(std::size_t work = 1);

}  // namespace freeway::planner
