#!/usr/bin/env python3
"""Where a plan's distance goes: on the legs to and from the depot, or between sites.

legs.py NAME.vrp PLAN.sol...: for each plan (CVRPLIB `.sol`, as `roboroute solve --sol` writes
it), its routes, the distance of their first and last legs (depot to first site, last site to
depot), the distance between sites, the total, and how full the routes are (task energy over
capacity times routes). Rounded Euclidean distances (TSPLIB's nint), as CVRPLIB's costs.
docs/performance.md compares crossing-free plans with plans with crossings by it.
"""
import math
import re
import sys


def read_vrp(path):
    coords, demand, capacity, section = {}, {}, None, None
    for line in open(path):
        t = line.split()
        if not t:
            continue
        if t[0].startswith("CAPACITY"):
            capacity = int(t[-1])
        elif t[0] == "NODE_COORD_SECTION":
            section = "coords"
        elif t[0] == "DEMAND_SECTION":
            section = "demand"
        elif t[0].endswith("_SECTION") or t[0] == "EOF":
            section = None
        elif section == "coords":
            coords[int(t[0])] = (float(t[1]), float(t[2]))
        elif section == "demand":
            demand[int(t[0])] = int(t[1])
    return coords, demand, capacity


def main():
    coords, demand, capacity = read_vrp(sys.argv[1])
    depot = min(coords)

    def d(a, b):
        (ax, ay), (bx, by) = coords[a], coords[b]
        return int(math.hypot(ax - bx, ay - by) + 0.5)

    print("plan,routes,legs,between_sites,total,fill")
    for path in sys.argv[2:]:
        # `.sol` sites are numbered from 1 after the depot: node k + 1 of the `.vrp`.
        routes = [
            [int(s) + depot for s in m.group(1).split()]
            for m in (re.match(r"Route #\d+:(.*)", line) for line in open(path))
            if m and m.group(1).split()
        ]
        legs = sum(d(depot, r[0]) + d(r[-1], depot) for r in routes)
        between = sum(d(a, b) for r in routes for a, b in zip(r, r[1:]))
        load = sum(demand[s] for r in routes for s in r)
        fill = load / (len(routes) * capacity)
        print(f"{path},{len(routes)},{legs},{between},{legs + between},{fill:.3f}")


if __name__ == "__main__":
    main()
