#!/usr/bin/env bash
# Requirement: the plugin contract (tribosim::sdk) includes no numerics header and does not link
# the numerics or FFTW; a plugin links tribosim::numerics exactly when its CMakeLists.txt lists
# it, and lists it exactly when its sources include a tribosim/numerics/ header.
# (docs/architecture.md, "Two libraries")
set -u
root=$(realpath "$1")
build=$(realpath "$2")
bad=""
fail() { bad="$bad
$1"; }
needed() { readelf -d "$1" | sed -nE 's/.*\(NEEDED\).*\[(.*)\].*/\1/p'; }

# 1. the contract's headers and sources reach no numerics header (nor FFTW)
for file in "$root"/sdk/include/tribosim/*.hpp "$root"/sdk/src/*.cpp; do
  if grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](tribosim/numerics/|fftw3)' "$file" > /dev/null; then
    fail "$file: a contract file includes a numerics header: $(grep -nE '#[[:space:]]*include[[:space:]]*[<"](tribosim/numerics/|fftw3)' "$file" | head -1)"
  fi
done
sdk_lib=$(ls "$build"/lib/libtribosim_sdk.so* 2> /dev/null | head -1)
if [ -z "$sdk_lib" ]; then
  fail "no libtribosim_sdk.so under $build/lib (build first)"
else
  needed "$sdk_lib" | grep -qE 'tribosim_numerics|fftw' && fail "$sdk_lib links the numerics or FFTW: $(needed "$sdk_lib" | tr '\n' ' ')"
fi

# 2. every in-tree plugin: sources, CMakeLists.txt and the built module agree
count=0
for list in "$root"/plugins/*/*/CMakeLists.txt; do
  dir=$(dirname "$list")
  name=$(basename "$(dirname "$dir")").$(basename "$dir")
  uses=no; lists=no; links=no
  grep -rqE '#[[:space:]]*include[[:space:]]*[<"]tribosim/numerics/' "$dir/src" && uses=yes
  grep -q 'LIBRARIES tribosim::numerics' "$list" && lists=yes
  [ "$uses" = "$lists" ] || fail "$name: sources use the numerics: $uses, CMakeLists.txt lists LIBRARIES tribosim::numerics: $lists"
  module="$build/lib/tribosim/plugins/$name.so"
  if [ ! -f "$module" ]; then
    fail "$name: no module $module (build first)"
    continue
  fi
  needed "$module" | grep -q tribosim_numerics && links=yes
  [ "$links" = "$lists" ] || fail "$name: lists tribosim::numerics: $lists, its module links libtribosim_numerics: $links"
  needed "$module" | grep -q tribosim_sdk || fail "$name: its module does not link libtribosim_sdk"
  count=$((count + 1))
done
[ "$count" -gt 0 ] || fail "no plugin checked"

if [ -n "$bad" ]; then
  echo "the contract and the numerics are not separated as required:$bad"
  exit 1
fi
echo "contract free of numerics; $count plugins link tribosim::numerics exactly when they list it"
