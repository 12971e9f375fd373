#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (run as root):
#   scripts/holoplan.sh demo   install what is missing, build (Release), run the main job on the bundled map
#   scripts/holoplan.sh test   install what is missing (and the MCAP reference reader from npm), build, run the
#                              whole test suite (also under ASan+UBSan)
# Environment: HOLOPLAN_JOBS (default: nproc), HOLOPLAN_SKIP_ASAN=1 skips the sanitizer build,
# HOLOPLAN_SKIP_FUZZ=1 skips the short libFuzzer runs, HOLOPLAN_FUZZ_SECONDS (default 15) sets their length,
# HOLOPLAN_SKIP_INSTALL=1 skips apt-get.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
mode=${1:-demo}
jobs=${HOLOPLAN_JOBS:-$(nproc)}

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libompl-dev coinor-libipopt-dev libfcl-dev liboctomap-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libpng-dev libcairo2-dev
  libgtest-dev libgmock-dev libbenchmark-dev ompl-demos python3 clang libclang-rt-14-dev libsodium-dev
  nodejs npm
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-matplotlib
  chromium chromium-driver parallel
)

install_packages() {
  [ "${HOLOPLAN_SKIP_INSTALL:-0}" = 1 ] && return 0
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
    # A nodejs package that bundles npm (and conflicts with Debian's) already gives the command.
    [ "$p" = npm ] && command -v npm >/dev/null 2>&1 && continue
    missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "== installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# The reference MCAP reader (@mcap/core, pinned by tests/mcap/node/package-lock.json) that the MCAP ctest runs;
# under CI that test fails when it is missing instead of skipping.
install_mcap_reference_reader() {
  echo "== npm ci: the reference MCAP reader (tests/mcap/node)"
  npm ci --prefix tests/mcap/node --no-audit --no-fund --loglevel=error
}

# Each mode states every option it depends on: a build folder's cache keeps the values of the previous
# configure, so a mode that left one out would inherit another mode's choice (e.g. tests OFF from demo).
build() {  # build DIR [cmake args...]
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja "$@"
  cmake --build "$dir" -j "$jobs"
}

run_fuzzers() {  # short libFuzzer runs of every parser (clang): file readers and the link's decoder
  local targets=(maps/image maps/map_server_yaml maps/movingai maps/movingai_scen maps/octomap maps/stations_yaml
                 kinematics/path_csv kinematics/trajectory_csv kinematics/trajectory_json kinematics/vehicle_yaml executor/protocol
                 mcap/mcap_reader executor/obstacles_yaml fleet/fleet_problem)
  echo "== libFuzzer: ${#targets[@]} parsers (map, scenario, stations, path, trajectory, vehicle, MCAP, obstacles, fleet problem files; the link protocol), ${HOLOPLAN_FUZZ_SECONDS:-15} s each"
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHOLOPLAN_BUILD_FUZZERS=ON -DHOLOPLAN_BUILD_TESTS=OFF -DHOLOPLAN_BUILD_BENCHMARKS=OFF -DHOLOPLAN_SANITIZE=OFF
  cmake --build build-fuzz -j "$jobs" --target "${targets[@]/#*\//fuzz_}"
  for mt in "${targets[@]}"; do
    local m=${mt%%/*} t=${mt##*/}
    mkdir -p "build-fuzz/corpus-$t"
    "build-fuzz/$m/fuzz_$t" "build-fuzz/corpus-$t" "$m/fuzz/corpus/$t" \
      -max_total_time="${HOLOPLAN_FUZZ_SECONDS:-15}" -max_len=8192 -rss_limit_mb=2048 \
      -artifact_prefix=build-fuzz/ 2>&1 | grep -E "^Done|ERROR|SUMMARY|deadly"
    [ "${PIPESTATUS[0]}" = 0 ] || { echo "fuzz_$t found a crash (see build-fuzz/)"; exit 1; }
  done
}

case "$mode" in
  demo)
    install_packages
    build build -DCMAKE_BUILD_TYPE=Release -DHOLOPLAN_BUILD_TESTS=OFF -DHOLOPLAN_BUILD_BENCHMARKS=OFF \
      -DHOLOPLAN_SANITIZE=OFF -DHOLOPLAN_BUILD_FUZZERS=OFF
    shift || true
    ./build/apps/holoplan/holoplan demo --out out/demo "$@"
    ;;
  test)
    install_packages
    install_mcap_reference_reader
    build build -DCMAKE_BUILD_TYPE=Release -DHOLOPLAN_BUILD_TESTS=ON -DHOLOPLAN_BUILD_BENCHMARKS=ON \
      -DHOLOPLAN_SANITIZE=OFF -DHOLOPLAN_BUILD_FUZZERS=OFF
    ctest --test-dir build --output-on-failure --no-tests=error -j "$jobs"
    if [ "${HOLOPLAN_SKIP_ASAN:-0}" != 1 ]; then
      echo "== AddressSanitizer + UndefinedBehaviorSanitizer build"
      build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHOLOPLAN_SANITIZE=ON -DHOLOPLAN_BUILD_TESTS=ON \
        -DHOLOPLAN_BUILD_BENCHMARKS=OFF -DHOLOPLAN_BUILD_FUZZERS=OFF
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        HOLOPLAN_UNDER_SANITIZER=1 ctest --test-dir build-asan --output-on-failure --no-tests=error -j "$jobs"
    fi
    [ "${HOLOPLAN_SKIP_FUZZ:-0}" = 1 ] || run_fuzzers
    ;;
  fuzz)
    install_packages
    run_fuzzers
    ;;
  *)
    echo "usage: $0 demo|test|fuzz" >&2
    exit 2
    ;;
esac
