// freeway as a library: load a scenario with freeway::scenarios, plan with the planner of
// this project, print the plan as freeway/plan@1 JSON.
#include <iostream>

#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "mine.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: plan_with_mine SCENARIO.json\n";
    return 2;
  }
  try {
    const freeway::Scenario s = freeway::scenarios::load_scenario(argv[1]);
    mine::StraightIfFree planner;
    const freeway::Plan plan = planner.plan(s, {{"margin", 0.05}});
    std::cout << freeway::scenarios::plan_to_json(plan).dump(2) << "\n";
    return plan.found() ? 0 : 1;
  } catch (const freeway::scenarios::InputError& e) {
    for (const auto& issue : e.issues()) std::cerr << issue.to_string() << "\n";
    return 2;
  }
}
