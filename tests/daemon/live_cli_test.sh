#!/usr/bin/env bash
# The live daemon end to end through its command line, on the built-in simulated sensors:
#   1. `orientd run` prints six can-utils frame lines per 10 Hz cycle and its status;
#   2. a recording replays (`orientd replay`) to the live output.csv byte for byte;
#   3. SIGTERM during full operation: exit 0 within 1 s, with a final status line.
# Usage: live_cli_test.sh ORIENTD WORKDIR
set -euo pipefail
orientd=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
counter() { awk -v k="$1" '$2 == k {print $3}' "$2"; }

echo "--- 1. frames on stdout"
"$orientd" run --duration 5 --quiet > "$work/frames.log"
cycles=$(counter output_cycles "$work/frames.log")
for id in 180 181 182 183 184 185; do
  n=$(grep -c " out $id#" "$work/frames.log" || true)
  [ "$n" = "$cycles" ] || fail "frame $id: $n lines for $cycles cycles"
done
grep -Eq '^\([0-9]+\.[0-9]{6}\) out 180#[0-9A-F]{16}$' "$work/frames.log" || fail "frame lines not in candump -L form"
echo "$cycles cycles, 6 frames each"

echo "--- 2. record, then replay byte for byte"
"$orientd" run --duration 15 --record "$work/rec" --no-frames --quiet > "$work/run.log"
grep -q "stopped by duration" "$work/run.log" || fail "run did not end by its duration"
late=$(counter late_inputs "$work/run.log")
drops=$(counter record_drops "$work/run.log")
[ "$drops" = 0 ] || fail "recording dropped $drops inputs"
[ "$late" = 0 ] || fail "$late inputs came after their cycle's cutoff (run.input_guard_s too small for this machine?)"
"$orientd" replay --config "$work/rec/config.toml" --gyro "$work/rec/gyro.csv" --trackers "$work/rec/trackers.csv" \
  --out "$work/replay.csv"
cmp "$work/rec/output.csv" "$work/replay.csv" || fail "replay of the recording differs from the live output"
echo "replay identical: $(($(wc -l < "$work/replay.csv") - 1)) outputs"

echo "--- 3. SIGTERM during operation"
"$orientd" run --duration 120 --no-frames > "$work/term.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  grep -q "^# orientd .* 3\.0 s" "$work/term.log" 2>/dev/null && break
  sleep 0.1
done
grep -q "^# orientd" "$work/term.log" || { kill -9 $pid; fail "daemon never reported status"; }
t0=$(date +%s%N)
kill -TERM $pid
rc=0
wait $pid || rc=$?
t1=$(date +%s%N)
ms=$(((t1 - t0) / 1000000))
[ $rc = 0 ] || fail "exit code $rc after SIGTERM"
[ $ms -lt 1000 ] || fail "took $ms ms to exit after SIGTERM"
grep -q "^# orientd final .*stopped by SIGTERM" "$work/term.log" || fail "no final status line"
echo "exit 0 in $ms ms: $(grep '^# orientd final' "$work/term.log")"
