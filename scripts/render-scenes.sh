#!/usr/bin/env bash
# Render perch's scene set with Blender's Cycles and judge it, the chip's way:
#
#   scripts/render-scenes.sh OUT [PER_KIND] [JOBS] [LENS.toml]
#
# renders PER_KIND scenes (default 32: seeds 0..15 the tuning split, 16..31
# the judging split) of each of the 16 kinds into OUT, in JOBS shards at once
# (default: the machine's cores, one thread each), then judges each shard and
# merges the verdicts into one table. With LENS.toml (a perch configuration
# with a [lens] section) the frames are seen through that lens and judged
# with that configuration; `perch accuracy --rendered OUT` without it judges
# them without the lens. Installs Blender and numpy from Debian
# when missing. A scene already in OUT is not rendered again, so an
# interrupted run continues where it stopped.
#
# On a cluster, run the shards as a job array instead, each with its K:
#   blender -b --python-exit-code 1 -P scripts/render_scenes.py -- --out OUT --shard K/N
#   perch accuracy --rendered OUT --shard K/N --verdicts OUT/verdicts-K.jsonl
# and merge once all have finished:
#   perch accuracy --merge OUT/verdicts-*.jsonl
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/render-scenes.sh OUT [PER_KIND] [JOBS] [LENS.toml]}
per_kind=${2:-32}
jobs=${3:-$(nproc)}
lens=()
config=()
if [ -n "${4:-}" ]; then
  lens=(--lens "$4")
  config=(--config "$4")
fi

if ! command -v blender >/dev/null 2>&1 || ! blender -b --python-expr "import numpy" >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y blender python3-numpy
fi
cargo build --release -p perch
mkdir -p "$out"
for k in $(seq 1 "$jobs"); do
  blender -b --python-exit-code 1 -P scripts/render_scenes.py -- \
    --out "$out" --per-kind "$per_kind" --shard "$k/$jobs" --threads 1 "${lens[@]}" >"$out/render-$k.log" 2>&1 &
done
wait
for k in $(seq 1 "$jobs"); do
  ./target/release/perch "${config[@]}" accuracy --rendered "$out" --shard "$k/$jobs" --verdicts "$out/verdicts-$k.jsonl" >/dev/null
done
./target/release/perch accuracy --merge "$out"/verdicts-*.jsonl
