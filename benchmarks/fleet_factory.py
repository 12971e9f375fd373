#!/usr/bin/env python3
"""The bundled factory with N factory-agv vehicles on seeded random station tasks (docs/fleet.md).

Usage: fleet_factory.py HOLOPLAN N [--runs R] [--seed S] [--time-limit T]
Each run: N vehicles start at N distinct stations drawn at random, visit one other random station
(5 s dwell) and return to their start; `holoplan fleet plan --json` plans them. Prints one line per
run and a summary: solved runs, planning time p50/p95, makespan over the alone makespan, violations.
"""
import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def problem(n, rng):
    stations = [s["name"] for s in yaml.safe_load(open(os.path.join(ROOT, "data/factory/stations.yaml")))["stations"]]
    starts = rng.sample(stations, n)
    others = [s for s in stations if s not in starts]
    vehicles = []
    for i, start in enumerate(starts):
        vehicles.append({"name": f"agv_{i + 1}", "vehicle": os.path.join(ROOT, "vehicles/factory-agv.yaml"),
                         "start": start, "tasks": [{"station": rng.choice(others), "dwell": 5}, start]})
    return {"map": os.path.join(ROOT, "data/factory/factory.yaml"),
            "stations": os.path.join(ROOT, "data/factory/stations.yaml"), "margin": 0.2, "vehicles": vehicles}


def percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(q * (len(values) - 1))))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("holoplan")
    ap.add_argument("n", type=int)
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=60.0)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    times, ratios, solved, violations = [], [], 0, 0
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(a.runs):
            path = os.path.join(tmp, f"fleet-{run}.yaml")
            with open(path, "w") as f:
                yaml.safe_dump(problem(a.n, rng), f)
            out = os.path.join(tmp, f"out-{run}")
            p = subprocess.run([a.holoplan, "fleet", "plan", "--problem", path, "--out", out, "--json",
                                "--time-limit", str(a.time_limit)], capture_output=True, text=True)
            j = json.loads(p.stdout.strip().splitlines()[-1])
            line = f"run {run}: exit {p.returncode} {j.get('status')} planning {j.get('planning_time_s', 0):.2f} s"
            if p.returncode == 0:
                solved += 1
                times.append(j["planning_time_s"])
                ratios.append(j["makespan_s"] / j["alone_makespan_s"])
                violations += j["pairwise_check"]["violations"]
                line += (f", makespan {j['makespan_s']:.1f} s / alone {j['alone_makespan_s']:.1f} s, "
                         f"min distance {j['pairwise_check']['min_distance_m']:.3f} m, reorders {j['reorders']}")
            else:
                line += ": " + j.get("error", p.stderr.strip())
            print(line, flush=True)
    print(f"N={a.n}: solved {solved}/{a.runs}", end="")
    if times:
        print(f", planning p50 {percentile(times, 0.5):.2f} s p95 {percentile(times, 0.95):.2f} s, makespan/alone "
              f"p50 {percentile(ratios, 0.5):.2f} max {max(ratios):.2f}, pairwise violations {violations}", end="")
    print()


if __name__ == "__main__":
    sys.exit(main())
