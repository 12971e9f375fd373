#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds examples/ against it with find_package(holoplan).
set -euo pipefail
build_dir=$1 source_dir=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build_dir" --prefix "$prefix" > /dev/null
cmake -S "$source_dir/examples" -B "$prefix/examples-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$prefix/examples-build" > /dev/null
"$prefix/examples-build/01_kinematics" "$source_dir/vehicles/factory-agv.yaml"
