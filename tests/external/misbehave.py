#!/usr/bin/env python3
"""External planners that misbehave, one way each (the first argument), for the tests of
freeway's exec planner: every way must end in a clear status and leave the sweep going.

  sleep     reads the request, then sleeps for ever (status timeout)
  garbage   prints text that is not JSON (error)
  flood     prints 100 MB (error: over the output limit)
  exit3     complains on stderr and exits with status 3 (error)
  segfault  dereferences a null pointer (error: killed by SIGSEGV)
  badplan   prints a plan whose second waypoint is not a pose (error, with its JSON pointer)
  wall      prints the straight line from start to goal, through whatever is between (fail)
  valid     prints the straight line (a valid plan where nothing is in the way)
  request   answers no_path with what it was given as the message (JSON): the request's
            keys, options, seed, time limit, first obstacle, environment and folder
"""

import ctypes
import json
import os
import sys
import time


def straight(request):
    s, g = request["scenario"]["start"], request["scenario"]["goal"]
    return {"format": "freeway/plan@1", "status": "found", "waypoints": [s, g], "motions": ["translate"]}


def main():
    mode = sys.argv[1]
    request = json.load(sys.stdin)
    if mode == "sleep":
        print("sleeping", file=sys.stderr, flush=True)
        while True:
            time.sleep(60)
    elif mode == "garbage":
        print("this is not JSON {")
    elif mode == "flood":
        chunk = "x" * (1 << 20)
        for _ in range(100):
            sys.stdout.write(chunk)
    elif mode == "exit3":
        print("first line\nmisbehave.py: giving up on " + request["scenario"]["name"], file=sys.stderr)
        return 3
    elif mode == "segfault":
        sys.stderr.write("about to crash\n")
        sys.stderr.flush()
        ctypes.string_at(0)
    elif mode == "badplan":
        plan = straight(request)
        plan["waypoints"] = [plan["waypoints"][0], "north"]
        json.dump(plan, sys.stdout)
    elif mode == "request":
        scenario = request["scenario"]
        seen = {
            "format": request["format"],
            "keys": sorted(request),
            "scenario_keys": sorted(scenario),
            "options": request["options"],
            "seed": request["seed"],
            "time_limit": request["time_limit"],
            "obstacle": scenario["obstacles"][0],
            "pieces": len(request["pieces"]["obstacles"][0]),
            "env": sorted(os.environ),
            "cwd": os.getcwd(),
            "stdin_closed": sys.stdin.read() == "",
        }
        json.dump({"format": "freeway/plan@1", "status": "no_path", "message": json.dumps(seen)}, sys.stdout)
    elif mode in ("wall", "valid"):
        json.dump(straight(request), sys.stdout)
    else:
        print("unknown mode " + mode, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
