#!/usr/bin/env bash
# Installs the Python module of a build tree into a temporary prefix and imports it from there.
#   run_install_test.sh BUILD_DIR INSTALL_DIR   (INSTALL_DIR relative to the prefix)
set -euo pipefail
build_dir="$1"
install_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" --component python > /dev/null
cd "$work"
PYTHONPATH="$work/prefix/$install_dir" /usr/bin/python3 -c '
import seqsync, sys
assert seqsync.__file__.startswith(sys.argv[1]), seqsync.__file__
demos = seqsync.generate("box", demos=3, rate=20)
assert len(seqsync.sync_points(demos).groups) == 3
' "$work/prefix/$install_dir"
