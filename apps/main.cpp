// freeway: the command line over the harness, planners and scenario files.
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>
#include <vector>

#include "freeway/harness/commands.hpp"

int main(int argc, char** argv) {
  using namespace freeway;
  CLI::App app{"freeway: plan paths for polygon robots in 2D worlds and verify them"};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "Print the version and exit");

  std::vector<std::string> validate_files;
  auto* validate = app.add_subcommand("validate", "Check scenario files and summarise them");
  validate->add_option("scenario", validate_files, "Scenario JSON files")->required()->check(CLI::ExistingFile);

  harness::PlanCommand plan_cmd;
  std::string method, search;
  double margin = 0;
  int alternatives = 0;
  bool geometry = false;
  auto* plan = app.add_subcommand("plan", "Plan a path for a scenario and print the plan JSON");
  plan->add_option("scenario", plan_cmd.scenario_path, "Scenario JSON file")->required()->check(CLI::ExistingFile);
  auto* method_opt = plan->add_option("--method", method, "Planner (see `freeway methods`; default cso)");
  auto* search_opt = plan->add_option("--search", search, "Graph search: astar, dijkstra, bfs, best-first");
  auto* margin_opt = plan->add_option("--margin", margin, "Safety margin in metres (>= 0)");
  auto* alt_opt = plan->add_option("--alternatives", alternatives, "Up to K further distinct routes");
  auto* geom_opt = plan->add_flag("--geometry", geometry, "Include C-obstacles and roadmap in the plan");
  plan->add_option("-o,--output", plan_cmd.output, "Write the plan JSON here instead of stdout");

  auto* methods = app.add_subcommand("methods", "List the planners and their parameters");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : harness::exit_bad_input;
  }
  if (version) {
    std::cout << "freeway " << FREEWAY_VERSION << "\n";
    return 0;
  }
  if (*validate) return harness::validate(validate_files, std::cout, std::cerr);
  if (*plan) {
    if (*method_opt) plan_cmd.method = method;
    if (*search_opt) plan_cmd.overrides["search"] = search;
    if (*margin_opt) plan_cmd.overrides["margin"] = margin;
    if (*alt_opt) plan_cmd.overrides["alternatives"] = static_cast<double>(alternatives);
    if (*geom_opt) plan_cmd.overrides["geometry"] = geometry;
    return harness::plan(plan_cmd, std::cout, std::cerr);
  }
  if (*methods) return harness::list_methods(std::cout);
  std::cout << app.help();
  return harness::exit_bad_input;
}
