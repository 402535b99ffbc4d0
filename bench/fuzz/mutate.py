#!/usr/bin/env python3
"""Mutation runs of the command line: no input may crash roboroute or hang it.

mutate.py ROBOROUTE SECONDS SEED OUT (from the project's root): for SECONDS, runs ROBOROUTE on
mutated inputs and keeps each failure in OUT/fail-N (its files and its command). The inputs:
E-n22-k4 (`.vrp`, its `.sol`, its JSON plan), an explicit-weight `.vrp`, the one-way network
example and its JSON plan, a small grid map with its mission (`solve`, `check`, `--initial`),
with CLI options set to extreme values; and random missions of degenerate geometry (every site
on one point, on the depot, collinear, duplicates) and extreme capacities, rates and limits,
whose plans `check` must accept. A failure is an exit code other than 0-4, a panic, a signal,
or a run over 20 s (every run has an iteration limit). Prints the number of runs and failures.
"""
import json
import os
import random
import re
import subprocess
import sys
import time

rr, seconds, seed, out = os.path.abspath(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
rng = random.Random(seed)
work = os.path.join(out, "work")
os.makedirs(work, exist_ok=True)
read = lambda p: open(p).read()
E22 = read("crates/roboroute/fixtures/E-n22-k4.vrp")
AISLES = read("examples/network-aisles.json")
EXPLICIT = """NAME : ex7\nTYPE : CVRP\nDIMENSION : 7\nEDGE_WEIGHT_TYPE : EXPLICIT
EDGE_WEIGHT_FORMAT : LOWER_ROW\nCAPACITY : 10\nEDGE_WEIGHT_SECTION\n5\n7 3\n9 6 4\n4 8 9 5
6 2 7 8 3\n8 9 3 2 6 5\nDEMAND_SECTION\n1 0\n2 3\n3 4\n4 2\n5 5\n6 3\n7 4\nDEPOT_SECTION\n1\n-1\nEOF\n"""
MAP = "type octile\nheight 6\nwidth 8\nmap\n........\n.@@..@@.\n........\n.@@..@@.\n........\n........\n"
MAP_MISSION = json.dumps({
    "name": "m", "map": {"file": "m.map", "connectivity": 8, "blocked": []},
    "depot": {"id": "d", "cell": [0, 0]}, "travel_energy_rate": 1,
    "robots": [{"id": "r", "count": 2, "capacity": 100}],
    "sites": [{"id": "a", "cell": [7, 5], "task_energy": 3}, {"id": "b", "cell": [3, 2], "task_energy": 4},
              {"id": "c", "cell": [0, 5], "task_energy": 4}]}, indent=1)


def plan_of(name, text, fmt="--json"):
    path = os.path.join(work, name)
    open(path, "w").write(text)
    subprocess.run([rr, "solve", path, "--iterations", "30", fmt, path + ".plan"], capture_output=True)
    return read(path + ".plan")


E22_PLAN, AISLES_PLAN = plan_of("e22.vrp", E22), plan_of("aisles.json", AISLES)
SOL = plan_of("e22.vrp", E22, "--sol")
VALUES = ["-1", "0", "1e308", "NaN", "inf", "-inf", "99999999999999999999", "", "x", "1.5", "-0",
          "4294967297", "18446744073709551616", "1e-320", '"a"', "null", "[]", "{}", "true"]
OPTIONS = ["--capacity", "--travel-energy", "--max-sites", "--max-distance", "--reserve", "--robots",
           "--seed", "--time-limit", "--threads"]
OPTION_VALUES = ["0", "-1", "1e308", "NaN", "inf", "1", "0.0001", "18446744073709551615", "3", "100"]


def mutate(s):
    for _ in range(rng.randint(1, 4)):
        lines, k = s.split("\n"), rng.randrange(6)
        if k == 0 and s:
            i = rng.randrange(len(s))
            s = s[:i] + chr(rng.randrange(32, 127)) + s[i + 1:]
        elif k == 1:
            nums = list(re.finditer(r"-?\d+(\.\d+)?", s))
            if nums:
                m = rng.choice(nums)
                s = s[:m.start()] + rng.choice(VALUES) + s[m.end():]
        elif k == 2 and len(lines) > 1:
            del lines[rng.randrange(len(lines))]
            s = "\n".join(lines)
        elif k == 3:
            lines.insert(rng.randrange(len(lines)), rng.choice(lines))
            s = "\n".join(lines)
        elif k == 4 and s:
            i = rng.randrange(len(s))
            s = s[:i] + s[i + rng.randint(1, 20):]
        elif k == 5:
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            s = "\n".join(lines)
    return s


def maybe_mutate(s):
    """`s` mutated, or as it is in a third of the runs (so that extreme options meet valid input)."""
    return s if rng.random() < 0.33 else mutate(s)


def options(names=OPTIONS):
    if rng.random() < 0.5:
        return []
    return sum(([rng.choice(names), rng.choice(OPTION_VALUES)] for _ in range(rng.randint(1, 2))), [])


def degenerate_mission():
    geo = rng.randrange(5)
    num = lambda *v: rng.choice(v)
    def pos(i):
        return [(num(0, 1, -1, 1e9, 1e15, 0.5, 1e-9, rng.uniform(-100, 100)),
                 num(0, 1, -1, 1e9, 1e15, 0.5, 1e-9, rng.uniform(-100, 100))),
                (3, 3), (i, 0), (50, 50), (rng.randint(0, 3), rng.randint(0, 3))][geo]
    sites = [{"id": f"s{i}", "x": pos(i)[0], "y": pos(i)[1], "task_energy": num(0, 1, 5, 1e308, 1e-300, rng.randint(0, 60))}
             for i in range(rng.randint(0, 12))]
    robots = []
    for k in range(rng.randint(1, 3)):
        r = {"id": f"r{k}", "capacity": num(0, 1, 10, 100, 1e308, 1e-300, rng.randint(1, 500))}
        for key, values in [("count", [1, 2, 4]), ("travel_energy_rate", [0, 0.5, 1, 2, 1e308, 1e-300]),
                            ("max_sites", [0, 1, 2, 4]), ("max_distance", [0, 1, 10, 100, 1e308]),
                            ("reserve", [0, 1, 50, 1e308])]:
            if rng.random() < 0.3:
                r[key] = rng.choice(values)
        robots.append(r)
    depot = (50, 50) if geo == 3 else (num(0, 50, 3), num(0, 50, 3))
    return json.dumps({"depot": {"id": "d", "x": depot[0], "y": depot[1]}, "sites": sites, "robots": robots})


def case():
    """Files and command of one run; `checked` when the plan written must pass `check`."""
    k = rng.randrange(12)
    it = ["--iterations", "30"]
    if k == 0:
        return {"i.vrp": maybe_mutate(E22)}, ["solve", "i.vrp", "--seed", "1"] + it + rng.choice(
            [[], ["--method", "paper"], ["--method", "sweep"], ["--method", "savings"],
             ["--method", "exact", "--time-limit", "2"], ["--crossings", "allow"], ["--robots", "3"],
             ["--objective", "makespan"]]) + options(), False
    if k == 1:
        return {"i.vrp": E22, "p.sol": mutate(SOL)}, ["check", "i.vrp", "p.sol"], False
    if k == 2:
        return {"i.json": maybe_mutate(AISLES)}, ["solve", "i.json"] + it + rng.choice(
            [[], ["--method", "paper"], ["--method", "sweep"], ["--method", "savings"]]) + options(), False
    if k == 3:
        return {"m.map": mutate(MAP), "i.json": MAP_MISSION}, ["solve", "i.json"] + it, False
    if k == 4:
        return {"m.map": MAP, "i.json": mutate(MAP_MISSION)}, ["solve", "i.json"] + it, False
    if k == 5:
        return {"i.json": AISLES, "p.json": mutate(AISLES_PLAN)}, ["check", "i.json", "p.json"] + options(OPTIONS[:5]), False
    if k == 6:
        return {"i.vrp": E22, "p.json": mutate(E22_PLAN)}, ["check", "i.vrp", "p.json"] + options(OPTIONS[:5]), False
    if k == 7:
        return {"i.vrp": mutate(EXPLICIT)}, ["solve", "i.vrp"] + it + rng.choice(
            [[], ["--method", "savings"], ["--method", "exact"], ["--crossings", "allow"]]), False
    if k == 8:
        return {"i.vrp": E22, "p.json": maybe_mutate(E22_PLAN)}, ["solve", "i.vrp", "--initial", "p.json"] + it + options(OPTIONS[:5]), False
    if k == 9:
        return {"i.vrp": E22, "p.sol": mutate(SOL)}, ["solve", "i.vrp", "--initial", "p.sol"] + it + options(OPTIONS[:5]), False
    if k == 10:
        return {"i.json": AISLES, "p.json": mutate(AISLES_PLAN)}, ["solve", "i.json", "--initial", "p.json"] + it, False
    method = rng.choice(["paper", "sweep", "savings", "best", "exact"])
    extra = ["--time-limit", "3"] if method == "exact" else []
    return {"m.json": degenerate_mission()}, ["solve", "m.json", "--method", method, "--json", "p.json"] + it + extra + rng.choice(
        [[], ["--crossings", "allow"], ["--objective", "makespan"]]), True


def run(cmd):
    try:
        p = subprocess.run([rr] + cmd, cwd=work, capture_output=True, timeout=20)
        err = p.stderr.decode(errors="replace")
        return p.returncode, err, p.returncode in (0, 1, 2, 3, 4) and "panicked" not in err
    except subprocess.TimeoutExpired:
        return "timeout", "", False


end, runs, failures = time.time() + seconds, 0, 0
while time.time() < end:
    runs += 1
    files, cmd, checked = case()
    for name, text in files.items():
        open(os.path.join(work, name), "w").write(text)
    code, err, ok = run(cmd)
    if ok and checked and code in (0, 3):
        code, err, ok = run(["check", "m.json", "p.json"])
        ok = ok and code in (0, 3)
        cmd = cmd + ["&&", "check", "m.json", "p.json"]
    if not ok:
        failures += 1
        keep = os.path.join(out, f"fail-{failures}")
        os.makedirs(keep, exist_ok=True)
        for name, text in files.items():
            open(os.path.join(keep, name), "w").write(text)
        open(os.path.join(keep, "cmd"), "w").write(f"roboroute {' '.join(cmd)}\nexit: {code}\n{err[-3000:]}")
print(f"runs {runs} failures {failures}")
