// The plugin's entry points: the interface version it is built with, and its planners.
#include <memory>

#include "freeway/planner/plugin.hpp"
#include "mine.hpp"

FREEWAY_PLUGIN(registrar) {
  registrar.add("mine", "the straight line when it is free", [] { return std::make_unique<mine::StraightIfFree>(); });
}
