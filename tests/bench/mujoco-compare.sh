#!/usr/bin/env bash
# Steps the same creature in MuJoCo and in evoswim for the same simulated time and
# prints both costs and their ratio (a benchmark, not a test): per physics step, at
# MuJoCo's timestep equal to our mean physics step, and per step of 0.05 s.
#   bash tests/bench/mujoco-compare.sh [CREATURE.json] [EVALS]
# Installs the `mujoco` package from PyPI into tests/bench/.venv the first time.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
creature="${1:-public/creatures/reference.json}"
evals="${2:-40}"
venv=tests/bench/.venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet mujoco
fi
[ -x target/release/evoswim ] || cargo build --release --bin evoswim
xml="$(mktemp --suffix=.xml)"
trap 'rm -f "$xml"' EXIT
ours="$(target/release/evoswim bench --creature "$creature" --evals "$evals")"
# MuJoCo steps at the size of our physics steps: the export's timestep is 0.05 s
# over our mean number of physics steps a step, rounded.
k="$(python3 -c 'import json,sys; print(max(1, round(json.loads(sys.argv[1])["substeps"])))' "$ours")"
target/release/evoswim mjcf --creature "$creature" --out "$xml" --substeps "$k" > /dev/null
"$venv/bin/python" tests/bench/mujoco_compare.py "$xml" "$evals" "$ours"
