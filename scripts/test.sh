#!/usr/bin/env bash
# Set up, build, and run the whole default test suite (ctest, two jobs), then check formatting.
# Usage: bash scripts/test.sh [extra ctest arguments]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
cd "$root"
ctest --preset release -LE slow "$@"
bash "$root/scripts/check-format.sh"
