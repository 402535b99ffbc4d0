#!/usr/bin/env python3
"""A CVRPLIB `EUC_2D` instance as an `EXPLICIT` one, without positions.

explicit.py NAME.vrp OUT.vrp: the same depot, sites, demands and capacity, with the distances as
a `FULL_MATRIX` of TSPLIB's rounded Euclidean distances (nint) and no `NODE_COORD_SECTION`, as
an instance given by a matrix (road or map distances) arrives. The plans cost the same either
way; only what needs positions (crossings, SVG, the sweep) is gone. docs/performance.md
measures the search's numbering of sites without positions on such copies.
"""
import math
import sys


def main(src, dst):
    header, points, demands, depots, section = [], [], [], [], None
    for line in open(src):
        s = line.strip()
        if not s:
            continue
        if s in ("NODE_COORD_SECTION", "DEMAND_SECTION", "DEPOT_SECTION"):
            section = s
        elif s == "EOF":
            break
        elif section is None:
            if s.startswith("EDGE_WEIGHT_TYPE"):
                header += ["EDGE_WEIGHT_TYPE : EXPLICIT", "EDGE_WEIGHT_FORMAT : FULL_MATRIX"]
            else:
                header.append(s)
        elif section == "NODE_COORD_SECTION":
            t = s.split()
            points.append((float(t[1]), float(t[2])))
        elif section == "DEMAND_SECTION":
            demands.append(s)
        else:
            depots.append(s)
    with open(dst, "w") as out:
        out.write("\n".join(header) + "\nEDGE_WEIGHT_SECTION\n")
        for p in points:
            out.write(" ".join(str(math.floor(math.dist(p, q) + 0.5)) for q in points) + "\n")
        out.write("DEMAND_SECTION\n" + "\n".join(demands) + "\n")
        out.write("DEPOT_SECTION\n" + "\n".join(depots) + "\nEOF\n")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: explicit.py NAME.vrp OUT.vrp")
    main(sys.argv[1], sys.argv[2])
