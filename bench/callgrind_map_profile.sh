#!/bin/sh
# Instruction counts per call of the map update and frontier extraction (docs/performance.md).
# valgrind cannot run the start-up code of the image codec libraries the full SDK links
# (libhwy uses rdtscp), so the profile driver is linked here from the map, frontier and core
# objects alone. Usage, after building intentnav_map_profile_driver:
#   bench/callgrind_map_profile.sh build [out-dir]
set -eu
build=${1:-build}
out=${2:-/tmp/intentnav-callgrind}
mkdir -p "$out"
o="$build/sdk/CMakeFiles/intentnav_core.dir/src"
c++ -O3 "$build/bench/CMakeFiles/intentnav_map_profile_driver.dir/map_profile_driver.cpp.o" \
  "$o"/map/*.o "$o"/frontier/*.o "$o"/core/*.o \
  "$build/sim/CMakeFiles/intentnav_sim.dir/world/box_scene.cpp.o" \
  -lopencv_imgproc -lopencv_core -o "$out/profile_driver"
for run in "depth 20" "depth_mm 20" "frontiers448 20" "hall 5"; do
  set -- $run
  valgrind --tool=callgrind --callgrind-out-file="$out/cg.$1.out" "$out/profile_driver" "$1" "$2" \
    2>/dev/null
  echo "== $1 (instructions per call)"
  callgrind_annotate --inclusive=yes --threshold=100 "$out/cg.$1.out" 2>/dev/null |
    grep -E 'intentnav::(map|frontier)::' | grep -v -E 'RenderDepth|Cast|anonymous namespace\)::[A-Z]' |
    awk -v n="$2" '{ gsub(",", "", $1); c = $1 / n; f = $0; sub(/^[^?]*\?\?\?:/, "", f);
      sub(/\(.*/, "", f); if (c >= 50000) printf "%12.0f  %s\n", c, f }' | sort -rn | uniq
done
