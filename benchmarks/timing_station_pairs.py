#!/usr/bin/env python3
"""Issue 5's speed goal on typical station-to-station paths: random station pairs of the bundled
factory map, planned once each with `holoplan plan`, then timed with `holoplan timing --json`
(best of --repeat runs, since the wall time of one run drifts with the machine's load).

    benchmarks/timing_station_pairs.py [--build build] [--pairs 60] [--seed 1] [--repeat 3] [-- TIMING ARGS]

e.g. `-- --no-jerk-limits`. Prints one line per pair and a summary: the end-to-end time
(`timing_time_s`: grid, reachability, Ipopt, resampling, final check), Ipopt's share, and Ipopt's
duration over the fine-grid reachability optimum."""
import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def station_names(path):
    names = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("- name:"):
                names.append(line.split(":", 1)[1].strip())
    return names


def percentile(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--pairs", type=int, default=60)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("timing_args", nargs="*")
    args = parser.parse_args()

    cli = os.path.join(args.build, "apps", "holoplan", "holoplan")
    factory = os.path.join(ROOT, "data", "factory")
    vehicle = os.path.join(ROOT, "vehicles", "factory-agv.yaml")
    names = station_names(os.path.join(factory, "stations.yaml"))
    rng = random.Random(args.seed)
    pairs = []
    while len(pairs) < args.pairs:
        a, b = rng.sample(names, 2)
        if (a, b) not in pairs:
            pairs.append((a, b))

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        path_csv, traj_csv = os.path.join(tmp, "path.csv"), os.path.join(tmp, "traj.csv")
        for a, b in pairs:
            plan = subprocess.run([cli, "plan", "--map", os.path.join(factory, "factory.yaml"), "--vehicle", vehicle,
                                   "--stations", os.path.join(factory, "stations.yaml"), "--from", a, "--to", b,
                                   "--path-out", path_csv, "--json"], capture_output=True, text=True)
            if plan.returncode != 0:
                print(f"{a} -> {b}: plan failed ({plan.returncode}): {plan.stderr.strip()}")
                continue
            length = json.loads(plan.stdout)["path_length"]
            best = None
            for _ in range(args.repeat):
                run = subprocess.run([cli, "timing", "--path", path_csv, "--vehicle", vehicle, "--out", traj_csv,
                                      "--json"] + args.timing_args, capture_output=True, text=True)
                if run.returncode != 0:
                    print(f"{a} -> {b}: timing failed ({run.returncode}): {run.stderr.strip()}")
                    best = None
                    break
                d = json.loads(run.stdout)
                if best is None or d["timing_time_s"] < best["timing_time_s"]:
                    best = d
            if best is None:
                continue
            gap = best["optimum_duration"] / best["reachability_duration"] - 1.0
            rows.append((a, b, length, best, gap))
            print(f"{a} -> {b}: {length:.1f} m, {1e3 * best['timing_time_s']:.1f} ms (Ipopt part "
                  f"{1e3 * best.get('ipopt_time_s', 0.0):.1f} ms, {best['grid_points']} points, "
                  f"{best.get('ipopt_iterations', 0)} iterations), {best['duration']:.2f} s, "
                  f"+{100 * gap:.3f}% over reachability, solver {best['solver']}", flush=True)

    if not rows:
        sys.exit("no pair timed")
    ms = [1e3 * r[3]["timing_time_s"] for r in rows]
    gaps = [100 * r[4] for r in rows]
    print(f"\n{len(rows)} pairs ({' '.join(args.timing_args) or 'default options'}): end to end median "
          f"{statistics.median(ms):.1f} ms, p90 {percentile(ms, 0.9):.1f} ms, max {max(ms):.1f} ms; "
          f"{sum(m <= 40.0 for m in ms)}/{len(ms)} within 40 ms; Ipopt over reachability median "
          f"{statistics.median(gaps):.3f}%, max {max(gaps):.3f}%")


if __name__ == "__main__":
    main()
