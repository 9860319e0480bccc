#!/usr/bin/env bash
# Simulation speed of the whole chip in Verilator, Icarus and rust-hdl's
# simulator, on the same frames (the figures in docs/figures.md, "Co-simulation speed").
#   1. a reduced configuration (64x48, K = 32, 2 MHz clock), three frames, every simulator;
#   2. the default configuration (640x480), one full frame in Verilator, and the
#      first millisecond of it in Icarus and rust-hdl (a full frame takes hours there).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p perch
perch=target/release/perch
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/small.toml" <<'TOML'
[frame]
width = 64
height = 48
[region]
valid_radius = 10
bar_diameter_min = 3
bar_diameter_max = 16
[hough]
shift = 4
[extract]
hough_floor = 16
[clock]
system_hz = 2000000
[pwm]
period_us = 2500
TOML
small=()
for k in clean cables near-vertical; do
  $perch scene --config "$dir/small.toml" --kind $k --seed 1 --out "$dir/small-$k.png" >/dev/null
  small+=("$dir/small-$k.png")
done
$perch scene --kind clean --seed 2 --out "$dir/full.png" >/dev/null
for sim in verilator icarus rust-hdl; do
  $perch sim --config "$dir/small.toml" --simulator $sim "${small[@]}" | tail -1
done
$perch sim "$dir/full.png" | tail -1
for sim in icarus rust-hdl; do
  $perch sim --simulator $sim --stop-after-ms 1 "$dir/full.png" | tail -1 || true
done
