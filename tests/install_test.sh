#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds examples/ against it with find_package(holoplan)
# (one example per installed component), runs each and checks its exit code and the numbers it prints
# against values computed here from the inputs. Exits non-zero on the first mismatch.
set -euo pipefail
build_dir=$(cd "$1" && pwd) source_dir=$(cd "$2" && pwd)
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build_dir" --prefix "$prefix" > /dev/null
# The timing's public headers are installed, its internals (src/) are not.
test -f "$prefix/include/holoplan/timing/timing.hpp" || { echo "holoplan/timing/timing.hpp not installed"; exit 1; }
if find "$prefix/include" -name grid.hpp -o -name reachability.hpp | grep -q .; then
  echo "timing internals installed: $(find "$prefix/include" -name grid.hpp -o -name reachability.hpp)"; exit 1
fi
cmake -S "$source_dir/examples" -B "$prefix/examples-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$prefix/examples-build" > /dev/null
bin=$prefix/examples-build
vehicle=$source_dir/vehicles/factory-agv.yaml

# run NAME ARGS...: runs the example, fails unless it exits 0, leaves its output in $out.
run() {
  local name=$1 code=0
  shift
  out=$("$bin/$name" "$@") || code=$?
  printf '%s\n' "$out"
  if [ "$code" -ne 0 ]; then
    echo "FAIL: $name exited $code" >&2
    exit 1
  fi
}
# field LINE_PREFIX [WORD]: the WORD-th (default 1st) number after the line that starts with LINE_PREFIX.
field() {
  printf '%s\n' "$out" | awk -v p="$1" -v w="${2:-1}" 'index($0, p) == 1 { $0 = substr($0, length(p) + 1); print $w; exit }'
}
# near WHAT GOT WANT TOL: |GOT - WANT| <= TOL, else fail naming WHAT.
near() {
  if ! awk -v g="$2" -v w="$3" -v t="$4" 'BEGIN { d = g - w; exit !(g != "" && (d < 0 ? -d : d) <= t) }'; then
    echo "FAIL: $1 is '$2', expected $3 +- $4" >&2
    exit 1
  fi
}

# 01 (kinematics): world (0.3, 0.1) m/s at heading 0.5 rad is 0.3 cos 0.5 + 0.1 sin 0.5 m/s along body
# x: the rods turn at that / r (r = 0.025 m); the slip speed is (l_t / 2) |omega| = 0.35 * 0.2 m/s.
run 01_kinematics "$vehicle"
near "rod_front" "$(field rod_front)" "$(awk 'BEGIN { print (0.3 * cos(0.5) + 0.1 * sin(0.5)) / 0.025 }')" 0.001
near "slip speed" "$(field 'slip speed')" 0.07 0.0001

# near_angle WHAT GOT WANT TOL: the same for headings, modulo 2 pi (paths unwrap theta).
near_angle() {
  if ! awk -v g="$2" -v w="$3" -v t="$4" 'BEGIN { pi = atan2(0, -1); d = g - w; d -= 2 * pi * int(d / (2 * pi) + (d < 0 ? -0.5 : 0.5));
                                                  exit !(g != "" && (d < 0 ? -d : d) <= t) }'; then
    echo "FAIL: $1 is '$2', expected $3 +- $4 (modulo 2 pi)" >&2
    exit 1
  fi
}

# 02 (maps + planner): the path ends exactly at the goal station's pose and is collision-free.
run 02_plan_between_stations "$source_dir/data/factory/factory.yaml" "$source_dir/data/factory/stations.yaml" \
  "$vehicle" dock_1 dock_2 "$prefix/path.csv"
near "end x" "$(field end 1)" 7.6 1e-4
near "end y" "$(field end 2)" 29 1e-4
near_angle "end theta" "$(field end 3)" 1.5708 1e-4
near "collides at pose" "$(field 'collides at pose')" -1 0
# At least the straight distance between the stations (28 m), at most twice it.
near "length" "$(field length)" 42 14

# 03 (the timing): 4 m along body x, rest to rest, is the jerk-limited S-curve with the speed
# reached (1.2 m/s, 0.5 m/s^2, 2.5 m/s^3): T = d / v + v / a + a / j = 4 / 1.2 + 2.4 + 0.2 s.
printf 'x,y,theta\n0,0,0\n4,0,0\n' > "$prefix/straight.csv"
run 03_time_a_path "$vehicle" "$prefix/straight.csv"
near "duration" "$(field duration)" "$(awk 'BEGIN { print 4 / 1.2 + 2.4 + 0.2 }')" 0.006
near "largest limit ratio" "$(field 'largest limit ratio')" 0.5 0.500001
# ... and the planned path: within the limits too.
run 03_time_a_path "$vehicle" "$prefix/path.csv"
near "largest limit ratio" "$(field 'largest limit ratio')" 0.5 0.500001

# 04 (executor): the simulated vehicle ends within a centimetre of the move's end (0.3, 0.2, 0.5).
run 04_execute_on_the_simulator "$vehicle"
near "final position error" "$(field 'final position error')" 0 0.01
near "end x" "$(field end 1)" 0.3 0.01
near "end y" "$(field end 2)" 0.2 0.01
near_angle "end theta" "$(field end 3)" 0.5 0.02
# The Python package (when the build has it): importable from the install prefix alone, away from the
# source and build trees, and its extension finds the installed libraries.
python_dir=$(sed -n 's/^HOLOPLAN_PYTHON_INSTALL_DIR:STRING=//p' "$build_dir/CMakeCache.txt")
if [ -f "$build_dir/python/holoplan/__init__.py" ] && [ -n "$python_dir" ]; then
  python=$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' "$build_dir/CMakeCache.txt")
  test -f "$prefix/$python_dir/holoplan/__init__.py" || { echo "FAIL: holoplan not installed in $prefix/$python_dir"; exit 1; }
  out=$(cd "$prefix" && PYTHONPATH="$prefix/$python_dir" "${python:-/usr/bin/python3}" -c '
import sys, holoplan
assert holoplan.__file__.startswith(sys.argv[1]), holoplan.__file__
v = holoplan.load_vehicle(sys.argv[2])
r = holoplan.time_path([[0, 0, 0], [4, 0, 0]], v)
print("duration", r.duration)' "$prefix" "$vehicle")
  printf '%s\n' "$out"
  near "python duration" "$(field duration)" "$(awk 'BEGIN { print 4 / 1.2 + 2.4 + 0.2 }')" 0.006
fi
echo "install test: all examples passed"
