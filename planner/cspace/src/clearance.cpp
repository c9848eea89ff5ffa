#include "freeway/planner/cspace/clearance.hpp"

namespace freeway::planner {

double effective_rotation_weight(const Scenario& s, double requested) {
  return requested >= 0 ? requested : s.robot.radius();
}

}  // namespace freeway::planner
