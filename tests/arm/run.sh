#!/usr/bin/env bash
# Runs C unit test programs built for a Cortex-M under QEMU (semihosting) and fails if
# any of them fails, hangs or does not end with its "N checks, 0 failed" summary.
#
#   tests/arm/run.sh [--timeout S] --machine MACHINE TEST.elf... [--machine MACHINE TEST.elf...]
#
# Each TEST.elf runs on the QEMU machine named before it (mps2-an385: Cortex-M3,
# mps2-an386: Cortex-M4F), as many at once as there are processors. A test passes when
# QEMU exits with status 0 (the program's exit status, through semihosting) and its
# output ends with "NAME: N checks, 0 failed", N > 0. A failing test's whole output is
# shown; a test still running after the timeout (default 180 s) is stopped and fails.
set -uo pipefail

timeout_s=180
machine=""
jobs=()  # "machine elf" pairs
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s="$2"; shift 2 ;;
    --machine) machine="$2"; shift 2 ;;
    -*) echo "error: unknown option $1" >&2; exit 2 ;;
    *)
      [ -n "$machine" ] || { echo "error: --machine must come before $1" >&2; exit 2; }
      [ -f "$1" ] || { echo "error: $1 does not exist" >&2; exit 2; }
      jobs+=("$machine $1"); shift ;;
  esac
done
[ ${#jobs[@]} -gt 0 ] || { echo "error: no test program given" >&2; exit 2; }
command -v qemu-system-arm >/dev/null || { echo "error: qemu-system-arm not found (run 'make setup')" >&2; exit 1; }

logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT

# One test: QEMU's output in $logs/N.out, then "status seconds" in $logs/N.result.
run_one() {
  local index="$1" machine="$2" elf="$3" start end status
  start=$(date +%s.%N)
  timeout --kill-after=10 "$timeout_s" \
    qemu-system-arm -machine "$machine" -nographic -monitor none -semihosting -kernel "$elf" \
    </dev/null >"$logs/$index.out" 2>&1
  status=$?
  end=$(date +%s.%N)
  echo "$status $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')" >"$logs/$index.result"
}

parallel=$(nproc 2>/dev/null || echo 2)
start=$(date +%s.%N)
for index in "${!jobs[@]}"; do
  while [ "$(jobs -pr | wc -l)" -ge "$parallel" ]; do wait -n; done
  read -r machine elf <<< "${jobs[$index]}"
  run_one "$index" "$machine" "$elf" &
done
wait

failed=0
for index in "${!jobs[@]}"; do
  read -r machine elf <<< "${jobs[$index]}"
  name=$(basename "$elf" .elf)
  read -r status seconds < "$logs/$index.result"
  summary=$(grep -E "^$name: [0-9]+ checks, [0-9]+ failed\$" "$logs/$index.out" | tail -n 1)
  problem=""
  if [ "$status" -eq 124 ] || [ "$status" -eq 137 ]; then
    problem="still running after ${timeout_s} s: stopped (a hang, or a test too slow for the emulator)"
  elif [ "$status" -ne 0 ]; then
    problem="exit status $status"
  elif ! [[ "$summary" =~ :\ ([1-9][0-9]*)\ checks,\ 0\ failed$ ]]; then
    problem="exit status 0 but no \"$name: N checks, 0 failed\" summary"
  fi
  if [ -z "$problem" ]; then
    printf '  ok    %-10s %-11s %-17s %5s s   %s\n' "$machine" "$(basename "$(dirname "$elf")")" "$name" "$seconds" "${summary#"$name: "}"
  else
    failed=$((failed + 1))
    printf 'FAIL    %-10s %-11s %-17s %5s s   %s\n' "$machine" "$(basename "$(dirname "$elf")")" "$name" "$seconds" "$problem"
    echo "---- output of $elf on $machine:"
    cat "$logs/$index.out"
    echo "----"
  fi
done
total=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
echo "${#jobs[@]} test programs under QEMU, $failed failed, ${total} s"
[ "$failed" -eq 0 ]
