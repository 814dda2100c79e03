#!/usr/bin/env bash
# Steps the same creature in MuJoCo and in evoswim for the same simulated time and
# prints both costs and their ratio (a benchmark, not a test).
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
target/release/evoswim mjcf --creature "$creature" --out "$xml" > /dev/null
ours="$(target/release/evoswim bench --creature "$creature" --evals "$evals")"
"$venv/bin/python" tests/bench/mujoco_compare.py "$xml" "$evals" "$ours"
