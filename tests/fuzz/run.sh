#!/usr/bin/env bash
# Runs the libFuzzer harnesses (tests/fuzz/fuzz_*.c, built by `make test-fuzz`) for a
# bounded time each and fails on the first crash, sanitizer report, leak, broken
# invariant or hung input.
#
#   tests/fuzz/run.sh [--seconds S] [--jobs N] BUILD_DIR NAME...
#
# Each fuzzer starts from its checked-in seed corpus (tests/fuzz/corpus/NAME, never
# written) and a fresh working corpus (BUILD_DIR/corpus/NAME), with a fixed seed, so
# that a run is reproducible up to where the time runs out. N fuzzers run at once
# (default 2). A failing fuzzer's log is shown, with the input that failed, saved as
# BUILD_DIR/artifacts/NAME-crash-..., which `BUILD_DIR/tests/fuzz/NAME FILE` replays.
set -uo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
seconds=20
parallel=2
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) parallel="$2"; shift 2 ;;
    -*) echo "error: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -ge 2 ] || { echo "usage: $0 [--seconds S] [--jobs N] BUILD_DIR NAME..." >&2; exit 2; }
build="$1"; shift

# The longest input each fuzzer is given, bytes: a command line and more, a number, an
# upload line, a session of commands with uploads.
declare -A max_len=([fuzz_command]=256 [fuzz_number]=64 [fuzz_cal_text]=1024 [fuzz_device]=2048)

run_one() {
  local name="$1" binary="$build/tests/fuzz/$1" seeds="$here/corpus/${1#fuzz_}"
  local work="$build/corpus/$name" log="$build/logs/$name.log"
  [ -x "$binary" ] || { echo "error: $binary not built" >&2; return 2; }
  [ -d "$seeds" ] || { echo "error: no seed corpus $seeds" >&2; return 2; }
  rm -rf "$work" && mkdir -p "$work" "$build/logs" "$build/artifacts"
  # -timeout: an input running over 10 s is a hang; -rss_limit_mb: a runaway is a failure.
  "$binary" -seed=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="${max_len[$name]:-4096}" \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$name-" "$work" "$seeds" >"$log" 2>&1
}

summary() {
  local name="$1" log="$build/logs/$1.log" runs edges total corpus seeds
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  total=$(sed -n 's/.*(\([0-9]*\) inline 8-bit counters).*/\1/p' "$log" | head -n 1)
  edges=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2)
  seeds=$(find "$here/corpus/${name#fuzz_}" -type f | wc -l)
  corpus=$(grep -o 'corp: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2)
  printf '%-14s %9s runs in %ss, coverage %s of the %s edges linked, corpus %s inputs from %s seeds\n' \
    "$name" "$runs" "$seconds" "$edges" "$total" "$corpus" "$seeds"
}

pids=(); names=(); failed=0
wait_one() {
  local pid="${pids[0]}" name="${names[0]}"
  pids=("${pids[@]:1}"); names=("${names[@]:1}")
  if wait "$pid"; then
    summary "$name"
  else
    failed=1
    echo "FAILED: $name (log: $build/logs/$name.log)"
    tail -n 60 "$build/logs/$name.log"
  fi
}
for name in "$@"; do
  [ ${#pids[@]} -lt "$parallel" ] || wait_one
  run_one "$name" & pids+=($!); names+=("$name")
done
while [ ${#pids[@]} -gt 0 ]; do wait_one; done
exit "$failed"
