#include "freeway/planner/budget.hpp"

#include <sstream>

namespace freeway::planner {

struct ScopedBudget::State {
  BudgetLimits limits;
  std::chrono::steady_clock::time_point start;
  std::chrono::steady_clock::time_point deadline;
  std::uint64_t work = 0;
  std::uint64_t next_clock_check = 0;
};

namespace {

thread_local ScopedBudget::State* current_budget = nullptr;

}  // namespace

ScopedBudget::ScopedBudget(const BudgetLimits& limits) : previous_(current_budget), state_(new State) {
  state_->limits = limits;
  state_->start = std::chrono::steady_clock::now();
  if (limits.time_limit_s > 0) {
    state_->deadline = state_->start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                           std::chrono::duration<double>(limits.time_limit_s));
  }
  current_budget = state_;
}

ScopedBudget::~ScopedBudget() {
  current_budget = previous_;
  delete state_;
}

std::uint64_t ScopedBudget::work() const {
  return state_->work;
}

double ScopedBudget::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - state_->start).count();
}

void check_budget(std::size_t work) {
  ScopedBudget::State* b = current_budget;
  if (!b) return;
  b->work += work;
  if (b->limits.node_budget > 0 && b->work > b->limits.node_budget) {
    std::ostringstream os;
    os << "node budget of " << b->limits.node_budget << " exhausted";
    throw BudgetExceeded(BudgetExceeded::Kind::nodes, os.str());
  }
  if (b->limits.time_limit_s > 0 && b->work >= b->next_clock_check) {
    b->next_clock_check = b->work + 16;
    if (std::chrono::steady_clock::now() >= b->deadline) {
      std::ostringstream os;
      os << "time limit of " << b->limits.time_limit_s << " s reached";
      throw BudgetExceeded(BudgetExceeded::Kind::time, os.str());
    }
  }
}

}  // namespace freeway::planner
