#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds tests/install against it, runs it.
set -euo pipefail
build_dir="$1"
source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > /dev/null
cmake -S "$source_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/build" -j2 > /dev/null
"$work/build/consumer"
test -x "$work/prefix/bin/seqsync"
test -x "$work/prefix/bin/seqsync-bench"  # what `seqsync bench` runs, next to seqsync
