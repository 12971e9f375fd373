#!/usr/bin/env python3
"""Issue 5's speed goal on typical station-to-station paths: random station pairs of the bundled
factory map, planned once each with `holoplan plan`, then timed with `holoplan timing --json`
(best of --repeat runs, since the wall time of one run drifts with the machine's load).

    benchmarks/timing_station_pairs.py [--build build] [--pairs 60] [--seed 1] [--repeat 3]
                                       [--compare-build OTHER_BUILD] [-- TIMING ARGS]

e.g. `-- --no-jerk-limits`. Prints one line per pair and a summary: the end-to-end time
(`timing_time_s`: grid, reachability, Ipopt, resampling, final check), Ipopt's share, Ipopt's
duration over the fine-grid reachability optimum, the duration over the jerk-free optimum
(`optimum_duration`, a lower bound when jerk limits are enforced), and an independent check of the
written trajectory (JSON, full precision): every actuator speed, every first difference of the actuator
rates against the acceleration limits and, when the vehicle file has jerk limits and they are
enforced, every second divided difference against the jerk limits (issue 24). With --compare-build, the
same path is also timed once by that build's `holoplan` (e.g. main's), and the durations compared."""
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


def vehicle_limits(path):
    """The `limits:` keys of a vehicle file (flat `key: value` lines)."""
    keys = ("rod_speed", "sprocket_speed", "rod_accel", "sprocket_accel", "rod_jerk", "sprocket_jerk")
    limits = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.split("#", 1)[0].strip().partition(":")
            if key in keys:
                limits[key] = float(value)
    return limits


def sample_ratio(trajectory_json, limits, jerk):
    """Largest |value| / limit over the samples: rates, first and second differences of the rates."""
    with open(trajectory_json) as f:
        doc = json.load(f)
    col = {name: i for i, name in enumerate(doc["columns"])}
    names = ("phi_dot", "psi_f_dot", "psi_r_dot")
    speed = (limits["rod_speed"], limits["sprocket_speed"], limits["sprocket_speed"])
    accel = (limits["rod_accel"], limits["sprocket_accel"], limits["sprocket_accel"])
    jerks = (limits.get("rod_jerk"), limits.get("sprocket_jerk"), limits.get("sprocket_jerk"))
    t = [row[col["t"]] for row in doc["samples"]]
    u = [[row[col[n]] for n in names] for row in doc["samples"]]
    worst = 0.0
    for k in range(len(t)):
        for i in range(3):
            worst = max(worst, abs(u[k][i]) / speed[i])
            if k + 1 < len(t):
                worst = max(worst, abs(u[k + 1][i] - u[k][i]) / (t[k + 1] - t[k]) / accel[i])
            if jerk and jerks[i] and 0 < k < len(t) - 1:
                h0, h1 = t[k] - t[k - 1], t[k + 1] - t[k]
                j = 2.0 * ((u[k + 1][i] - u[k][i]) / h1 - (u[k][i] - u[k - 1][i]) / h0) / (h0 + h1)
                worst = max(worst, abs(j) / jerks[i])
    return worst


def percentile(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--pairs", type=int, default=60)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--compare-build", help="another build folder whose holoplan times the same paths")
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
        path_csv, traj_csv = os.path.join(tmp, "path.csv"), os.path.join(tmp, "traj.json")
        limits = vehicle_limits(vehicle)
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
                                      "--format", "json", "--json"] + args.timing_args, capture_output=True, text=True)
                if run.returncode != 0:
                    print(f"{a} -> {b}: timing failed ({run.returncode}): {run.stderr.strip()}")
                    best = None
                    break
                d = json.loads(run.stdout)
                if best is None or d["timing_time_s"] < best["timing_time_s"]:
                    best = d
                    best["sample_ratio"] = sample_ratio(traj_csv, limits, d["jerk_enforced"])
            if best is None:
                continue
            if args.compare_build:
                other = subprocess.run([os.path.join(args.compare_build, "apps", "holoplan", "holoplan"), "timing",
                                        "--path", path_csv, "--vehicle", vehicle, "--out", traj_csv, "--json"] +
                                       args.timing_args, capture_output=True, text=True)
                best["compare_duration"] = json.loads(other.stdout)["duration"] if other.returncode == 0 else None
            gap = best["optimum_duration"] / best["reachability_duration"] - 1.0
            rows.append((a, b, length, best, gap))
            print(f"{a} -> {b}: {length:.1f} m, {1e3 * best['timing_time_s']:.1f} ms (Ipopt part "
                  f"{1e3 * best.get('ipopt_time_s', 0.0):.1f} ms, {best['grid_points']} points, "
                  f"{best.get('ipopt_iterations', 0)} iterations), {best['duration']:.2f} s, "
                  f"+{100 * gap:.3f}% over reachability, "
                  f"+{100 * (best['duration'] / best['optimum_duration'] - 1):.1f}% over the jerk-free optimum "
                  f"{best['optimum_duration']:.2f} s, sample ratio {best['sample_ratio']:.6f}, "
                  f"solver {best['solver']}" +
                  (f", compared build {best['compare_duration']:.4f} s "
                   f"({100 * (best['duration'] / best['compare_duration'] - 1):+.2f}%)"
                   if best.get("compare_duration") else ""), flush=True)

    if not rows:
        sys.exit("no pair timed")
    ms = [1e3 * r[3]["timing_time_s"] for r in rows]
    gaps = [100 * r[4] for r in rows]
    print(f"\n{len(rows)} pairs ({' '.join(args.timing_args) or 'default options'}): end to end median "
          f"{statistics.median(ms):.1f} ms, p90 {percentile(ms, 0.9):.1f} ms, max {max(ms):.1f} ms; "
          f"{sum(m <= 40.0 for m in ms)}/{len(ms)} within 40 ms; Ipopt over reachability median "
          f"{statistics.median(gaps):.3f}%, max {max(gaps):.3f}%")
    over = [100 * (r[3]["duration"] / r[3]["optimum_duration"] - 1) for r in rows]
    ratios = [r[3]["sample_ratio"] for r in rows]
    print(f"duration over the jerk-free optimum: median {statistics.median(over):.1f}%, min {min(over):.1f}%, "
          f"max {max(over):.1f}%; largest sample ratio (independent check) {max(ratios):.6f}")
    compared = [100 * (r[3]["duration"] / r[3]["compare_duration"] - 1) for r in rows if r[3].get("compare_duration")]
    if compared:
        print(f"against the compared build: {sum(c < -1e-6 for c in compared)} of {len(compared)} pairs shorter, "
              f"{sum(c > 1e-6 for c in compared)} longer; change median {statistics.median(compared):+.2f}%, "
              f"min {min(compared):+.2f}%, max {max(compared):+.2f}%")
    if max(ratios) > 1.0 + 1e-6:
        sys.exit("a sample is over a limit")


if __name__ == "__main__":
    main()
