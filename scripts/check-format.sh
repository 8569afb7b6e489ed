#!/usr/bin/env bash
# Fails when a C++ source differs from the project's .clang-format (clang-format 14, Debian 12).
# Fix with: clang-format -i $(git ls-files '*.cpp' '*.hpp')
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/railvib-format.log; then
  head -n 40 /tmp/railvib-format.log
  echo "railvib: sources are not formatted; run clang-format -i on the files above" >&2
  exit 1
fi
