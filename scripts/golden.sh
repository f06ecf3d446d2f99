#!/usr/bin/env bash
# Records every built-in scene's `deforma run --json` and `--out` files (summary, series, OBJ
# frames, glTF, PNG frames) at 1 and 2 threads into DIR, so a restructuring can be checked
# byte for byte: `scripts/golden.sh before; ...change...; scripts/golden.sh after; diff -r before after`.
set -euo pipefail
dir=${1:?usage: scripts/golden.sh DIR}
bin=${DEFORMA:-target/release/deforma}
mkdir -p "$dir"
for t in 1 2; do
  for s in $("$bin" scenes | awk '{print $1}'); do
    d="$dir/t$t/$s"
    rm -rf "$d"; mkdir -p "$d"
    steps=600
    RAYON_NUM_THREADS=$t "$bin" run "$s" --json > "$d/run.json"
    RAYON_NUM_THREADS=$t "$bin" run "$s" --steps $steps --out "$d/out" --fps 10 --frames obj \
      --export gltf --render png --size 160x90 > "$d/run.txt"
  done
done
# A larger net so the parallel sweep runs (bands), and the other integrators.
for t in 1 2; do
  for i in explicit-euler rk4 implicit-euler symplectic-euler; do
    d="$dir/t$t/big-$i"; rm -rf "$d"; mkdir -p "$d"
    RAYON_NUM_THREADS=$t "$bin" run goal --set net.nodes=[120,100] --set net.layout=structural-shear-bend \
      --set sim.integrator=$i --set sim.substeps=auto --steps 200 --json > "$d/run.json"
  done
done
# The f32 sweep (sim.precision = "f32"): the report's net (the flat sweep, the ball's hit,
# tearing) and the larger one (bands), each on its own and torn by a lower break force.
for t in 1 2; do
  for size in 20,20 120,100; do
    for brk in default 40; do
      d="$dir/t$t/f32-$size-$brk"; rm -rf "$d"; mkdir -p "$d"
      extra=(); [ "$brk" = default ] || extra=(--set net.break_force=$brk)
      RAYON_NUM_THREADS=$t "$bin" run goal --set sim.precision=f32 --set "net.nodes=[$size]" \
        --set net.layout=structural-shear-bend "${extra[@]}" --steps 600 --json > "$d/run.json"
    done
  done
done
echo "recorded into $dir"
