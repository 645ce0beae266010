#!/usr/bin/env bash
# The README's main command: set up, build, and run `aerial demo` on built-in data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
bash .ci/build.sh
./build/bin/aerial demo -o "${1:-aerial-demo}"
