#!/usr/bin/env python3
"""Random CVRP instances in TSPLIB format, for the exact method's measurements.

make.py SITES COUNT SEED DIR: COUNT instances of SITES sites uniform on a 1000 x 1000 square, the
depot at its centre, demands 1-10, capacity for 3 or 4 routes (drawn per instance), rounded
Euclidean distances (EUC_2D). Names: R-n{SITES+1}-{k:02d}.vrp.
"""
import os
import random
import sys

sites, count, seed, out = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
rng = random.Random(seed)
os.makedirs(out, exist_ok=True)
for k in range(count):
    pts = [(500, 500)] + [(rng.randint(0, 1000), rng.randint(0, 1000)) for _ in range(sites)]
    dem = [0] + [rng.randint(1, 10) for _ in range(sites)]
    routes = rng.choice([3, 4])
    cap = -(-sum(dem) // routes) + 2
    name = f"R-n{sites + 1}-{k:02d}"
    with open(os.path.join(out, f"{name}.vrp"), "w") as f:
        f.write(f"NAME : {name}\nTYPE : CVRP\nDIMENSION : {sites + 1}\n")
        f.write(f"EDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : {cap}\nNODE_COORD_SECTION\n")
        for i, (x, y) in enumerate(pts):
            f.write(f"{i + 1} {x} {y}\n")
        f.write("DEMAND_SECTION\n")
        for i, d in enumerate(dem):
            f.write(f"{i + 1} {d}\n")
        f.write("DEPOT_SECTION\n1\n-1\nEOF\n")
