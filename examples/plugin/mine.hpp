#pragma once
// "mine": the straight line from start to goal (and a turn in place at the goal), found
// only when freeway's exact motion check says it is free; otherwise no path, naming the
// obstacle in the way. A planner written against freeway::planner's interface.

#include "freeway/planner/planner.hpp"

namespace mine {

class StraightIfFree : public freeway::planner::Planner {
 public:
  freeway::Plan plan(const freeway::Scenario& scenario, const freeway::ParamMap& options) override;
};

}  // namespace mine
