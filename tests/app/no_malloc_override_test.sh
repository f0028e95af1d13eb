#!/usr/bin/env bash
# The shipped CLI is not a benchmark harness (STYLE.md habit 14): `seqsync` must import malloc and
# friends from the C library, never define (replace) them; only seqsync-bench, the program behind
# `seqsync bench`, counts allocations with its own malloc (bench/malloc_counter.hpp).
# Usage: no_malloc_override_test.sh SEQSYNC SEQSYNC_BENCH SANITIZED(0|1)
set -euo pipefail
seqsync="$1"
bench="$2"
sanitized="$3"
functions='malloc|calloc|realloc|memalign|posix_memalign|aligned_alloc'

# Dynamic symbols named like an allocation function, with their type (U: imported).
allocation_symbols() { nm -D "$1" | awk -v re="^(${functions})(@.*)?$" '$NF ~ re { print ($1 == "U" ? "U" : $(NF - 1)), $NF }'; }

defined="$(allocation_symbols "$seqsync" | grep -v '^U ' || true)"
if [[ -n "$defined" ]]; then
  echo "FAIL: $seqsync defines allocation functions (it must only import them):" >&2
  echo "$defined" >&2
  exit 1
fi
if ! allocation_symbols "$seqsync" | grep -q '^U malloc'; then
  echo "FAIL: $seqsync does not import malloc (nm -D found no 'U malloc'): is it the right file?" >&2
  exit 1
fi
# The check can see a replaced malloc: seqsync-bench has one (not under the sanitizers, which own malloc).
if [[ "$sanitized" != 1 ]] && ! allocation_symbols "$bench" | grep -q '^[TW] malloc'; then
  echo "FAIL: $bench does not define malloc: the allocation counting of seqsync bench is gone" >&2
  exit 1
fi
echo "ok: $seqsync imports malloc from the C library; $bench counts allocations with its own"
