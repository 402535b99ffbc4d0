"""PyVRP on one CVRPLIB instance, one run per seed, as CSV rows (instance,seed,cost,routes).

The peer measurement behind the E-n101 seed tables in docs/performance.md: the same instance,
time limit and rounding as `roboroute bench --crossings allow` (unlimited fleet), one thread.
Usage: python pyvrp_seeds.py FILE.vrp SECONDS SEED... (PyVRP 0.14: pip install pyvrp==0.14).
"""

import pathlib
import sys

from pyvrp import read, solve
from pyvrp.stop import MaxRuntime


def main() -> None:
    path, seconds, seeds = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
    data = read(path, round_func="round")
    name = pathlib.Path(path).stem
    print("instance,seed,cost,routes")
    for seed in seeds:
        res = solve(data, stop=MaxRuntime(seconds), seed=int(seed), display=False)
        best = res.best
        cost = best.distance() if res.is_feasible() else "infeasible"
        print(f"{name},{seed},{cost},{best.num_routes()}", flush=True)


if __name__ == "__main__":
    main()
