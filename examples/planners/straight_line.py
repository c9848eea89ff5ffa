#!/usr/bin/env python3
"""The smallest external planner for freeway's exec method: the straight line.

freeway writes one request object (format freeway/planner-request@1) on the standard
input and reads one plan (format freeway/plan@1) from the standard output; see
docs/external-planners.md. This planner ignores the obstacles: it drives straight from
the start to the goal, turning in place at the goal if the headings differ, and lets
freeway's exact check and the Box2D run judge the result.

    build/apps/freeway run scenarios/data/open-space.json --method exec \\
        --command python3 examples/planners/straight_line.py
"""

import json
import sys


def main():
    request = json.load(sys.stdin)
    if request.get("format") != "freeway/planner-request@1":
        print("straight_line.py: unsupported request format %r" % request.get("format"), file=sys.stderr)
        return 2
    scenario = request["scenario"]
    start, goal = scenario["start"], scenario["goal"]
    waypoints = [start, [goal[0], goal[1], start[2]]]
    motions = ["translate"]
    if goal[2] != start[2]:
        waypoints.append(goal)
        motions.append("rotate")
    plan = {
        "format": "freeway/plan@1",
        "status": "found",
        "message": "the straight line",
        "waypoints": waypoints,
        "motions": motions,
    }
    json.dump(plan, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
