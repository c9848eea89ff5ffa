#!/usr/bin/env python3
"""An exact visibility-graph planner for convex robots, as an external planner of freeway.

The robot translates at its start heading. Every convex obstacle piece (the request's
"pieces") is grown by the reflected robot (a Minkowski sum, the convex hull of the
pairwise vertex differences), the world bounds shrink by the robot's extent, and the
shortest path of the reference point among these C-obstacles runs along the visibility
graph of their vertices (and of the points where they meet the shrunken bounds): Dijkstra
over the segments that enter no C-obstacle's interior. With "margin" m > 0 every
C-obstacle also grows by a regular 32-gon circumscribing the disc of radius m, and the
bounds shrink by m, so the path keeps at least m from everything (a little more near
corners than freeway's cso planner, which grows by the disc itself).

Protocol: docs/external-planners.md. Python 3, standard library only.

    build/apps/freeway run scenarios/data/maze.json --method exec \\
        --command python3 examples/planners/visibility.py
"""

import heapq
import json
import math
import sys


def cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def convex_hull(points):
    """Counter-clockwise hull without collinear points (Andrew's monotone chain)."""
    pts = sorted(set((float(x), float(y)) for x, y in points))
    if len(pts) <= 2:
        return pts
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def is_convex(polygon):
    n = len(polygon)
    return all(cross(polygon[i], polygon[(i + 1) % n], polygon[(i + 2) % n]) >= 0 for i in range(n))


class ConvexRegion:
    """A convex polygon (counter-clockwise) with its box and unit edge normals."""

    def __init__(self, vertices):
        self.v = vertices
        xs = [p[0] for p in vertices]
        ys = [p[1] for p in vertices]
        self.box = (min(xs), min(ys), max(xs), max(ys))
        self.edges = []
        for i, a in enumerate(vertices):
            b = vertices[(i + 1) % len(vertices)]
            length = math.hypot(b[0] - a[0], b[1] - a[1])
            self.edges.append((a, (b[0] - a[0]) / length, (b[1] - a[1]) / length))

    def depth(self, p):
        """Smallest signed distance of p to the edges' lines: > 0 strictly inside."""
        return min(dx * (p[1] - a[1]) - dy * (p[0] - a[0]) for a, dx, dy in self.edges)

    def enters(self, p, q, eps):
        """Whether segment pq has a point deeper than eps inside (touching is allowed)."""
        bx0, by0, bx1, by1 = self.box
        if max(p[0], q[0]) <= bx0 + eps or min(p[0], q[0]) >= bx1 - eps:
            return False
        if max(p[1], q[1]) <= by0 + eps or min(p[1], q[1]) >= by1 - eps:
            return False
        lo, hi = 0.0, 1.0
        for a, dx, dy in self.edges:
            f0 = dx * (p[1] - a[1]) - dy * (p[0] - a[0])
            f1 = dx * (q[1] - a[1]) - dy * (q[0] - a[0])
            slope = f1 - f0
            if abs(slope) < 1e-300:
                if f0 <= eps:
                    return False
                continue
            t = (eps - f0) / slope
            if slope > 0:
                lo = max(lo, t)
            else:
                hi = min(hi, t)
            if lo >= hi:
                return False
        return lo < hi


def plan(request):
    scenario = request["scenario"]
    options = request.get("options", {})
    margin = float(options.get("margin", 0.0))
    start, goal = scenario["start"], scenario["goal"]
    answer = {"format": "freeway/plan@1", "status": "no_path", "waypoints": [], "margin": margin}

    robot = [tuple(p) for p in scenario.get("robot", {}).get("polygon", [[0.0, 0.0]])]
    if len(robot) >= 3 and not is_convex(robot):
        raise SystemExit("visibility.py: the robot of %s is not convex; this planner needs a convex robot"
                         % scenario["name"])
    # The robot translates at the start heading.
    if float(start[2]) != 0.0:
        c, s = math.cos(float(start[2])), math.sin(float(start[2]))
        robot = [(x * c - y * s, x * s + y * c) for x, y in robot]
    grow = [(-x, -y) for x, y in robot]
    if margin > 0:
        k = 32
        r = margin / math.cos(math.pi / k)
        disc = [(r * math.cos(2 * math.pi * i / k), r * math.sin(2 * math.pi * i / k)) for i in range(k)]
        grow = convex_hull([(g[0] + d[0], g[1] + d[1]) for g in grow for d in disc])

    xmin, ymin, xmax, ymax = scenario["bounds"]
    # The reference point's box: the robot (and the margin) stays inside the bounds.
    lo_x = xmin - min(x for x, _ in robot) + margin
    hi_x = xmax - max(x for x, _ in robot) - margin
    lo_y = ymin - min(y for _, y in robot) + margin
    hi_y = ymax - max(y for _, y in robot) - margin
    scale = max(1.0, abs(xmin), abs(ymin), abs(xmax), abs(ymax))
    eps = 1e-9 * scale

    regions = []
    for pieces in request["pieces"]["obstacles"]:
        for piece in pieces:
            hull = convex_hull([(p[0] + g[0], p[1] + g[1]) for p in piece for g in grow])
            if len(hull) >= 3:
                regions.append(ConvexRegion(hull))

    def in_box(p):
        return lo_x - eps <= p[0] <= hi_x + eps and lo_y - eps <= p[1] <= hi_y + eps

    def free(p):
        return in_box(p) and all(reg.depth(p) <= eps for reg in regions)

    s, g = (float(start[0]), float(start[1])), (float(goal[0]), float(goal[1]))
    if lo_x > hi_x or lo_y > hi_y or not free(s):
        answer["status"] = "invalid_start"
        return answer
    if goal[2] != start[2]:
        answer["message"] = "visibility.py translates at the start heading only; the goal heading differs"
        return answer
    if not free(g):
        answer["status"] = "invalid_goal"
        return answer

    nodes = [s, g]
    seen = {s, g}

    def add(p):
        if p not in seen and free(p):
            seen.add(p)
            nodes.append(p)

    box_lines = [(0, lo_x), (0, hi_x), (1, lo_y), (1, hi_y)]
    for reg in regions:
        n = len(reg.v)
        for i, a in enumerate(reg.v):
            add(a)
            b = reg.v[(i + 1) % n]
            # Where the C-obstacle's boundary meets the reference point's box.
            for axis, c in box_lines:
                da, db = a[axis] - c, b[axis] - c
                if (da < 0 < db) or (db < 0 < da):
                    t = da / (da - db)
                    p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
                    p[axis] = c
                    add((p[0], p[1]))

    def visible(p, q):
        return not any(reg.enters(p, q, eps) for reg in regions)

    # Dijkstra from the start; edges are tested when their tail is settled.
    dist = [math.inf] * len(nodes)
    prev = [-1] * len(nodes)
    dist[0] = 0.0
    heap = [(0.0, 0)]
    done = [False] * len(nodes)
    edges = 0
    while heap:
        d, i = heapq.heappop(heap)
        if done[i]:
            continue
        done[i] = True
        if i == 1:
            break
        p = nodes[i]
        for j, q in enumerate(nodes):
            if done[j]:
                continue
            nd = d + math.hypot(q[0] - p[0], q[1] - p[1])
            if nd < dist[j] and visible(p, q):
                edges += 1
                dist[j] = nd
                prev[j] = i
                heapq.heappush(heap, (nd, j))
    answer["stats"] = {"nodes": len(nodes), "edges": edges, "expanded": sum(done)}
    if not done[1]:
        return answer
    route = [1]
    while route[-1] != 0:
        route.append(prev[route[-1]])
    route.reverse()
    theta = start[2]
    waypoints = [[nodes[k][0], nodes[k][1], theta] for k in route]
    waypoints[0] = list(start)
    waypoints[-1] = list(goal)
    answer["status"] = "found"
    answer["length"] = dist[1]
    answer["waypoints"] = waypoints
    answer["motions"] = ["translate"] * (len(waypoints) - 1)
    return answer


def main():
    request = json.load(sys.stdin)
    if request.get("format") != "freeway/planner-request@1":
        print("visibility.py: unsupported request format %r" % request.get("format"), file=sys.stderr)
        return 2
    json.dump(plan(request), sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
