#!/usr/bin/env bash
# Cost per step against body size (issue 5): random creatures of 3, 5 and 10 body
# parts, each benchmarked in both engines; prints a Markdown table (a benchmark,
# not a test).
#   bash tests/bench/scaling.sh [EVALS]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
evals="${1:-20}"
[ -x target/release/evoswim ] || cargo build --release --bin evoswim
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
echo "| seed | body parts | DOFs | links | featherstone µs/step | µs per link | rapier µs/step |"
echo "|---|---|---|---|---|---|---|"
# Seeds whose random bodies have 3, 5 and 10 parts (evoswim random --seed S).
for seed in 3 12 11 130 2 27 8 6; do
  target/release/evoswim random --seed "$seed" --out "$dir/c.json" > /dev/null
  ours="$(target/release/evoswim bench --creature "$dir/c.json" --evals "$evals")"
  theirs="$(target/release/evoswim bench --creature "$dir/c.json" --evals "$evals" --engine rapier)"
  python3 - "$seed" "$ours" "$theirs" <<'PY'
import json, sys
seed, a, b = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3])
links = a["dofs"] + 1
print(f"| {seed} | {a['body_parts']} | {a['dofs']} | {links} | {a['micros_per_step']:.2f} | "
      f"{a['micros_per_step'] / links:.2f} | {b['micros_per_step']:.1f} |")
PY
done
