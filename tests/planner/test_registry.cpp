// The planner registry and option resolution.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "freeway/core/options.hpp"
#include "freeway/planner/planner.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

std::string error_of(const fp::PlannerInfo& info, const fw::ParamMap& scenario, const fw::ParamMap& overrides) {
  try {
    fp::resolve_options(info, scenario, overrides);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const fp::PlannerInfo& cso() {
  const fp::PlannerInfo* info = fp::find_planner("cso");
  if (!info) throw std::runtime_error("no cso planner");
  return *info;
}

}  // namespace

TEST(Registry, HoldsTheCsoPlanner) {
  ASSERT_FALSE(fp::registry().empty());
  const fp::PlannerInfo& info = cso();
  EXPECT_EQ(info.name, "cso");
  EXPECT_FALSE(info.summary.empty());
  ASSERT_TRUE(info.make);
  EXPECT_NE(info.make(), nullptr);
  EXPECT_EQ(fp::find_planner("no-such-planner"), nullptr);
  std::vector<std::string> names;
  for (const auto& p : info.params) names.push_back(p.name);
  const std::vector<std::string> first{"search", "margin", "alternatives", "geometry"};
  ASSERT_GE(names.size(), first.size());
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4), first);
  // The resource limits every planner honours come last.
  EXPECT_EQ(names[names.size() - 2], "time_limit");
  EXPECT_EQ(names.back(), "node_budget");
  // Names are unique across the registry.
  for (std::size_t i = 0; i < fp::registry().size(); ++i)
    for (std::size_t j = i + 1; j < fp::registry().size(); ++j)
      EXPECT_NE(fp::registry()[i].name, fp::registry()[j].name);
}

TEST(Registry, DefaultsAreDeclared) {
  const fw::ParamMap o = fp::resolve_options(cso(), {}, {});
  EXPECT_EQ(std::get<std::string>(o.at("search")), "astar");
  EXPECT_EQ(std::get<double>(o.at("margin")), 0.0);
  EXPECT_EQ(std::get<double>(o.at("alternatives")), 0.0);
  EXPECT_EQ(std::get<bool>(o.at("geometry")), false);
  EXPECT_EQ(std::get<double>(o.at("time_limit")), 0.0);
  EXPECT_EQ(std::get<double>(o.at("node_budget")), 0.0);
  EXPECT_EQ(o.size(), cso().params.size());
}

TEST(Registry, OverridesBeatScenarioDefaultsWhichBeatDeclaredOnes) {
  const fw::ParamMap scenario{{"margin", 0.05}, {"search", std::string("dijkstra")}};
  const fw::ParamMap o1 = fp::resolve_options(cso(), scenario, {});
  EXPECT_EQ(std::get<double>(o1.at("margin")), 0.05);
  EXPECT_EQ(std::get<std::string>(o1.at("search")), "dijkstra");
  const fw::ParamMap o2 = fp::resolve_options(cso(), scenario, {{"margin", 0.2}, {"alternatives", 3.0}});
  EXPECT_EQ(std::get<double>(o2.at("margin")), 0.2);
  EXPECT_EQ(std::get<double>(o2.at("alternatives")), 3.0);
  EXPECT_EQ(std::get<std::string>(o2.at("search")), "dijkstra");
}

TEST(Registry, ScenarioKeysForOtherPlannersAreIgnored) {
  const fw::ParamMap scenario{
      {"method", std::string("grid")}, {"objective", std::string("length")}, {"resolution", 0.1}};
  const fw::ParamMap o = fp::resolve_options(cso(), scenario, {});
  EXPECT_EQ(o.count("method"), 0u);
  EXPECT_EQ(o.count("resolution"), 0u);
  EXPECT_EQ(o.size(), cso().params.size());
}

TEST(Registry, UnknownOverrideSuggestsTheNearestName) {
  const std::string e = error_of(cso(), {}, {{"margn", 0.1}});
  EXPECT_NE(e.find("\"margn\""), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean \"margin\""), std::string::npos) << e;
  const std::string far = error_of(cso(), {}, {{"zzzzzzzz", 1.0}});
  EXPECT_NE(far.find("unknown option \"zzzzzzzz\""), std::string::npos) << far;
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
}

TEST(Registry, KindsChoicesAndRangesAreChecked) {
  EXPECT_NE(error_of(cso(), {}, {{"margin", -0.1}}).find("\"margin\""), std::string::npos);
  EXPECT_NE(error_of(cso(), {}, {{"margin", std::string("wide")}}).find("\"margin\""), std::string::npos);
  EXPECT_NE(error_of(cso(), {}, {{"margin", true}}).find("\"margin\""), std::string::npos);
  EXPECT_NE(error_of(cso(), {}, {{"alternatives", 1.5}}).find("integer"), std::string::npos);
  EXPECT_NE(error_of(cso(), {}, {{"alternatives", -1.0}}).find("\"alternatives\""), std::string::npos);
  EXPECT_NE(error_of(cso(), {}, {{"geometry", 1.0}}).find("\"geometry\""), std::string::npos);
  const std::string choice = error_of(cso(), {}, {{"search", std::string("astra")}});
  EXPECT_NE(choice.find("\"search\""), std::string::npos) << choice;
  EXPECT_NE(choice.find("did you mean \"astar\""), std::string::npos) << choice;
  EXPECT_NE(error_of(cso(), {}, {{"search", 2.0}}).find("\"search\""), std::string::npos);
  // A declared scenario key with a bad value is an error too, naming the parameter.
  const std::string sc = error_of(cso(), {{"margin", -1.0}}, {});
  EXPECT_NE(sc.find("scenario"), std::string::npos) << sc;
  EXPECT_NE(sc.find("\"margin\""), std::string::npos) << sc;
}

TEST(Registry, TextValuesAreParsed) {
  const fw::ParamMap o = fp::resolve_options(
      cso(), {},
      {{"margin", std::string("0.25")}, {"geometry", std::string("true")}, {"alternatives", std::string("2")}});
  EXPECT_EQ(std::get<double>(o.at("margin")), 0.25);
  EXPECT_EQ(std::get<bool>(o.at("geometry")), true);
  EXPECT_EQ(std::get<double>(o.at("alternatives")), 2.0);
}

TEST(Registry, EveryPlannerResolvesItsOwnDefaults) {
  for (const auto& info : fp::registry()) {
    const fw::ParamMap o = fp::resolve_options(info, {}, {});
    EXPECT_EQ(o.size(), info.params.size()) << info.name;
  }
}

TEST(Registry, ParamsAreTheOptionTablesDeclarations) {
  namespace fo = fw::opts;
  for (const auto& info : fp::registry()) {
    for (const fp::ParamSpec& p : info.params) {
      ASSERT_NE(p.option, nullptr) << info.name << " " << p.name;
      EXPECT_EQ(p.option, fo::find_option(fo::Block::planner, p.name)) << info.name << " " << p.name;
      EXPECT_TRUE(fo::takes(*p.option, info.name)) << info.name << " " << p.name;
      EXPECT_EQ(p.help, p.option->doc);
    }
    // Every option the table gives this planner is one of its params.
    for (const fo::OptionSpec* o : fo::block_options(fo::Block::planner)) {
      if (!fo::takes(*o, info.name)) continue;
      bool found = false;
      for (const fp::ParamSpec& p : info.params) found = found || p.option == o;
      EXPECT_TRUE(found) << info.name << " does not take " << o->name;
    }
  }
  // theta_slices: one range in the file, on the command line and in sweep entries.
  EXPECT_NE(error_of(cso(), {}, {{"theta_slices", 5000.0}}).find("must be <= 4096, got 5000"), std::string::npos);
  EXPECT_NO_THROW(fp::resolve_options(cso(), {{"rotation_weight", -1.0}}, {{"rotation_weight", std::string("-1")}}));
}
