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
# The MPI module (SEQSYNC_BUILD_MPI), where the installed seqsync opens it under a launcher.
if [[ -f "$build_dir/libseqsync_mpi.so" ]]; then
  compgen -G "$work/prefix/lib*/seqsync/libseqsync_mpi.so" >/dev/null || {
    echo "install: libseqsync_mpi.so is not installed in lib/seqsync" >&2
    exit 1
  }
  if command -v mpirun >/dev/null; then
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader TMPDIR="$work" \
      timeout --kill-after=10 120 mpirun -n 2 --oversubscribe "$work/prefix/bin/seqsync" eval --scene simple \
      --trials 2 --approaches sync >/dev/null
  fi
fi
