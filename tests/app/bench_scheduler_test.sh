#!/usr/bin/env bash
# holoplan bench on a scheduler (issue 20). One small benchmark is run whole and as 4 shards three ways:
# through GNU parallel on this machine; through GNU parallel's --sshlogin with ':' (this machine, no ssh:
# the command form the docs give for several machines); and as the 4 tasks of the Slurm array script,
# run here with Slurm's variables set. Each set of shards must hold disjoint runs, their merge exactly the
# whole run's run keys, and OMPL's ompl_benchmark_statistics must load the merged logs with every run.
# benchmarks/slurm/bench_array.sbatch is also syntax-checked (bash -n).
# Usage: bench_scheduler_test.sh HOLOPLAN SHARED_DIR SOURCE_DIR
set -euo pipefail
holoplan=$1 shared=$2 source=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/holoplan_bench_scheduler_XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
sbatch_script=$source/benchmarks/slurm/bench_array.sbatch

bash -n "$sbatch_script" || fail "$sbatch_script does not parse"

# 1 map x 4 queries x 3 planners (the baseline is added) x 2 runs = 24 runs, ~0.2 s each at most.
args=(--maps "$shared/maps/movingai_lacam_random/random-32-32-10.map"
      --vehicle "$source/vehicles/west-asada-prototype.yaml" --planners holoplan,RRTConnect
      --queries scen:4 --runs 2 --time-limit 0.2 --timing reachability --no-progress)
expected_runs=24

# The run keys (map, query, planner, run) of a runs.csv, sorted, one per line; fails on a repeated key.
keys() {
  python3 - "$1/runs.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
keys = ["|".join(r[c] for c in ("map", "query", "planner", "run")) for r in rows]
if len(set(keys)) != len(keys):
    sys.exit("%s: a run key is recorded twice" % sys.argv[1])
print("\n".join(sorted(keys)))
PY
}

# Runs in OMPL's database after loading `dir`'s logs with ompl_benchmark_statistics.
ompl_runs() {
  local dir=$1
  ompl_benchmark_statistics "$dir"/logs/*.log -d "$dir/bench.db" > "$dir/ompl_statistics.txt" 2>&1 ||
    fail "ompl_benchmark_statistics cannot load $dir/logs: $(tail -3 "$dir/ompl_statistics.txt")"
  python3 -c "import sqlite3, sys; print(sqlite3.connect(sys.argv[1]).execute('SELECT COUNT(*) FROM runs').fetchone()[0])" \
    "$dir/bench.db"
}

# Shards in $1/shard-1..4 -> merged into $1/merged, checked against the whole run.
check_shards() {
  local dir=$1 how=$2 total=0 i
  for i in 1 2 3 4; do
    [ -f "$dir/shard-$i/runs.csv" ] || fail "$how: shard $i wrote no runs.csv"
    total=$((total + $(keys "$dir/shard-$i" | grep -c .)))
  done
  [ "$total" = "$expected_runs" ] || fail "$how: the shards hold $total runs, the benchmark has $expected_runs"
  "$holoplan" bench merge --out "$dir/merged" "$dir"/shard-{1,2,3,4} > "$dir/merge.txt" 2>&1 ||
    fail "$how: bench merge: $(tail -3 "$dir/merge.txt")"
  diff <(keys "$work/whole") <(keys "$dir/merged") > "$dir/keys.diff" ||
    fail "$how: the merged run keys differ from the whole run's: $(head -5 "$dir/keys.diff")"
  local loaded
  loaded=$(ompl_runs "$dir/merged")
  [ "$loaded" = "$expected_runs" ] || fail "$how: OMPL's database has $loaded runs, not $expected_runs"
  echo "$how: 4 shards, $total runs, merged keys = the whole run's, OMPL loads $loaded runs"
}

start=$(date +%s)
"$holoplan" bench "${args[@]}" --out "$work/whole" > "$work/whole.txt" 2>&1 || fail "the whole run: $(tail -3 "$work/whole.txt")"
[ "$(keys "$work/whole" | grep -c .)" = "$expected_runs" ] || fail "the whole run does not hold $expected_runs runs"

# GNU parallel, this machine: 2 shards at a time; stop everything when one fails; -q passes each word
# as it is (a planner named BIT* or a path with a space stays one argument).
parallel -q --jobs 2 --halt now,fail=1 "$holoplan" bench "${args[@]}" --shard {}/4 --out "$work/local/shard-{}" \
  ::: 1 2 3 4 > "$work/local.txt" 2>&1 || fail "parallel: $(tail -3 "$work/local.txt")"
check_shards "$work/local" "parallel"

# GNU parallel's --sshlogin: ':' is this machine without ssh; node names go there on a cluster.
parallel -q --sshlogin 2/: --halt now,fail=1 "$holoplan" bench "${args[@]}" --shard {}/4 --out "$work/ssh/shard-{}" \
  ::: 1 2 3 4 > "$work/ssh.txt" 2>&1 || fail "parallel --sshlogin: $(tail -3 "$work/ssh.txt")"
check_shards "$work/ssh" "parallel --sshlogin"

# The Slurm array script's 4 tasks, with the variables sbatch --array=1-4 sets (job 42).
for i in 1 2 3 4; do
  SLURM_ARRAY_JOB_ID=42 SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=4 SLURM_ARRAY_TASK_COUNT=4 \
    HOLOPLAN=$holoplan BENCH_OUT=$work/slurm bash "$sbatch_script" "${args[@]}" > "$work/slurm-$i.txt" 2>&1 ||
    fail "bench_array.sbatch task $i: $(tail -3 "$work/slurm-$i.txt")"
done
check_shards "$work/slurm" "bench_array.sbatch"
# Outside an array task the script refuses to run (exit 2) instead of running the whole benchmark.
set +e
env -u SLURM_ARRAY_TASK_ID bash "$sbatch_script" "${args[@]}" > /dev/null 2>&1
code=$?
set -e
[ "$code" = 2 ] || fail "bench_array.sbatch outside an array task exited $code, not 2"
echo "all checks passed in $(( $(date +%s) - start )) s"
