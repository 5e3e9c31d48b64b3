#!/usr/bin/env bash
# Requirement: `cmake --install` gives a relocatable tribosim that finds its own plugins with no
# variable set, and an out-of-tree plugin builds against it with find_package(tribosim) and is
# loaded through TRIBOSIM_PLUGIN_PATH; its unit test builds with <tribosim/testing.hpp> and the
# shipped test main and passes; `tribosim new-plugin` scaffolds a plugin that builds against the
# install, loads, and whose test fails as scaffolded, to be filled in. (docs/plugins.md)
set -euo pipefail
# (grep without -q reads the whole listing: grep -q exits at the first match and, under
# pipefail, a listing longer than one write buffer then dies of SIGPIPE)
build_dir=$1
source_dir=$2
work=$build_dir/test_tmp/out_of_tree
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/install" > "$work/install.log"
# relocatable: move the installed tree and use it from its new place
mv "$work/install" "$work/moved"
prefix=$work/moved
env -u TRIBOSIM_PLUGIN_PATH "$prefix/bin/tribosim" plugins | grep "contact.polonsky_keer" > /dev/null
cmake -S "$source_dir/tests/out_of_tree/plugin" -B "$work/plugin_build" -G Ninja \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/plugin_build" > "$work/build.log"
# it uses no numerics, so it does not list tribosim::numerics and does not link them
if readelf -d "$work/plugin_build/criterion.max_pressure.so" | grep -q tribosim_numerics; then
  echo "criterion.max_pressure links libtribosim_numerics without listing it"; exit 1
fi
ctest --test-dir "$work/plugin_build" --output-on-failure > "$work/unit_test.log" \
    || { cat "$work/unit_test.log"; echo "the out-of-tree plugin's unit test failed"; exit 1; }
export TRIBOSIM_PLUGIN_PATH=$work/plugin_build
"$prefix/bin/tribosim" plugins | grep "criterion.max_pressure" > /dev/null
"$prefix/bin/tribosim" run "$source_dir/tests/out_of_tree/max_pressure.json" --quiet --out "$work/run"
grep -q '"limit.failed": 0' "$work/run/summary.json" || { echo "expected the 2 GPa limit to hold at 10 N"; exit 1; }
"$prefix/bin/tribosim" run "$source_dir/tests/out_of_tree/max_pressure.json" --quiet --out "$work/run_high" \
    --set parameters.load=500
grep -q '"limit.failed": 1' "$work/run_high/summary.json" || { echo "expected the limit to fail at 500 N"; exit 1; }

# the scaffold: builds and loads as generated; its test fails on the FAIL left to be replaced
"$prefix/bin/tribosim" new-plugin wear scaffolded_law --dir "$work/scaffold" > /dev/null
cmake -S "$work/scaffold" -B "$work/scaffold_build" -G Ninja \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/scaffold_configure.log"
cmake --build "$work/scaffold_build" > "$work/scaffold_build.log"
TRIBOSIM_PLUGIN_PATH=$work/scaffold_build "$prefix/bin/tribosim" plugins | grep "wear.scaffolded_law" > /dev/null \
    || { echo "the scaffolded plugin is not listed"; exit 1; }
if "$work/scaffold_build/wear_scaffolded_law_tests" > "$work/scaffold_test.log" 2>&1; then
    echo "the scaffolded test passed; it must fail until it is written"; exit 1
fi
grep -q "write the validation test of wear.scaffolded_law" "$work/scaffold_test.log" \
    && grep -q "1 passed | 1 failed" "$work/scaffold_test.log" \
    || { cat "$work/scaffold_test.log"; echo "the scaffolded test did not fail as scaffolded"; exit 1; }
echo "out-of-tree plugin: built, unit-tested, loaded and run; scaffold built, its test failing as scaffolded"
