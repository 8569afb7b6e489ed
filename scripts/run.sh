#!/usr/bin/env bash
# The main job: set up, build, and run the vehicle-track model on the embedded Brussels T2000
# case (1 mm rail step at 30 km/h). Results go to runs/default/ (or the folder given).
# Usage: bash scripts/run.sh [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
out="${1:-$root/runs/default}"
"$root/build/release/apps/railvib/railvib" track --out "$out"
