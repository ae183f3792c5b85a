#!/usr/bin/env bash
# ./run demo: the default sample end to end. Until the bake and runtime land this prints the
# basis self-check.
set -euo pipefail
build="$1"
"$build/bin/trillium" basis
