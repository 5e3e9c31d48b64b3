#!/usr/bin/env bash
# Requirements (docs/plugins.md): the quick-start wear law, taken from the docs' code block and
# built out of tree, counts each increment once inside a coupled group (depth = k p dS n); a
# second accumulator of the same depth adds its own increments; a lagged read sees the
# start-of-increment state, so wear.archard inside a coupled group with the
# contact wears as outside it; wear.archard with a wear_coefficient.constant node equals
# wear.archard with the same constant coefficient.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$build_dir/test_tmp/quick_start
rm -rf "$work"
mkdir -p "$work/plugin/src"
cmake --install "$build_dir" --prefix "$work/install" > "$work/install.log"
prefix=$work/install
docs=$source_dir/docs/plugins.md

# the first ```cpp block after "## Quick start", and the ```cmake block of "## Out of tree"
awk '/^## Quick start/ {q = 1} q && /^```cpp/ {c = 1; next} c && /^```/ {exit} c {print}' "$docs" \
    > "$work/plugin/src/my_law.cpp"
awk '/^## Out of tree/ {q = 1} q && /^```cmake/ {c = 1; next} c && /^```/ {exit} c {print}' "$docs" \
    > "$work/plugin/CMakeLists.txt"
grep -q "TRIBOSIM_PLUGIN(MyLaw" "$work/plugin/src/my_law.cpp" || { echo "no quick-start source in $docs"; exit 1; }
grep -q "tribosim_add_plugin(wear.my_law" "$work/plugin/CMakeLists.txt" || { echo "no out-of-tree CMakeLists in $docs"; exit 1; }
cmake -S "$work/plugin" -B "$work/plugin_build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/plugin_build" > "$work/build.log"
export TRIBOSIM_PLUGIN_PATH=$work/plugin_build
tribosim=$prefix/bin/tribosim

scalar() {  # scalar SUMMARY NAME
    python3 -c "import json, sys; print(repr(json.load(open(sys.argv[1]))['scalars'][sys.argv[2]]))" "$1" "$2"
}
check() {  # check DESCRIPTION PYTHON-EXPRESSION
    python3 -c "import sys; sys.exit(0 if ($2) else 1)" || { echo "FAILED: $1 ($2)"; exit 1; }
}

# 1. the quick-start law in a coupled group of two passes: depth = k p dS n = 1e-15 * 1e9 * 0.01 * 5
"$tribosim" run "$source_dir/tests/quick_start/quick_start.json" --quiet --out "$work/quick_start"
depth=$(scalar "$work/quick_start/summary.json" wear.max_wear_depth)
check "quick-start wear depth equals k p dS n (no double counting in the coupled group)" \
      "abs($depth - 5e-8) <= 1e-12 * 5e-8"
grep -q '"status": "ok"' "$work/quick_start/summary.json" || { echo "quick-start run not ok"; exit 1; }

# a second accumulator of the same depth, run after the group: both increments count once each
"$tribosim" run "$source_dir/tests/quick_start/quick_start.json" --quiet --out "$work/two_accumulators" \
    --set 'nodes.second={"plugin": "wear.archard", "params": {"coefficient": 1e-15, "body": "pin"}}' \
    --set 'outputs.scalars=["wear.*", "second.*"]'
depth=$(scalar "$work/two_accumulators/summary.json" second.max_wear_depth)
check "two accumulators of one depth: 2 k p dS n" "abs($depth - 1e-7) <= 1e-12 * 1e-7"

# 2. archard inside a coupled group with the contact wears as outside it
group=$source_dir/tests/quick_start/archard_group.json
"$tribosim" run "$group" --quiet --out "$work/in_group"
"$tribosim" run "$group" --quiet --out "$work/no_group" --set 'loop.coupling=[]'
inside=$(scalar "$work/in_group/summary.json" wear.max_wear_depth)
outside=$(scalar "$work/no_group/summary.json" wear.max_wear_depth)
check "archard in a coupled group wears as outside it" "abs($inside - $outside) <= 1e-6 * $outside"

# 3. a wear_coefficient.constant node equals the constant coefficient
"$tribosim" run "$group" --quiet --out "$work/constant" --set 'loop.coupling=[]' \
    --set 'nodes.wear.params={"coefficient": 5e-18, "body": "pin"}'
for name in wear.max_wear_depth wear.wear_volume wear.wear_rate; do
    a=$(scalar "$work/no_group/summary.json" $name)
    b=$(scalar "$work/constant/summary.json" $name)
    check "$name with a coefficient node equals the constant coefficient" "abs($a - $b) <= 1e-12 * abs($b)"
done
echo "quick start: built from docs/plugins.md, run in a coupled group, depth k p dS n"
