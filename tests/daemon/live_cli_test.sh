#!/usr/bin/env bash
# The live daemon end to end through its command line, on the built-in simulated sensors:
#   1. `orientd run` prints six can-utils frame lines per 10 Hz cycle and its status; `orientd
#      can-decode` checks them, tells a capture cut mid-set from a lost frame, and decodes every
#      set again with docs/orientd.dbc (a DBC with a wrong factor is caught);
#   2. a recording replays (`orientd replay`) to the live output.csv byte for byte;
#   3. SIGTERM during full operation: exit 0 within 1 s, with a final status line; SIGTERM and
#      SIGINT while the simulator prepares the run: exit 0 within 1 s;
#   4. `orientd status` (text and JSON) over the status socket; SIGHUP applies what may change
#      and refuses the rest;
#   5. persistent calibration: saved, restored at the next start, a corrupt file one warning;
#   6. a GPIO trigger whose chip is missing refuses start-up with one line;
#   7. a mistyped flag or sub-command gets the nearest valid one; check-config says "valid".
# Usage: live_cli_test.sh ORIENTD WORKDIR SOURCEDIR
set -euo pipefail
orientd=$1
work=$2
src=$3
rm -rf "$work"
mkdir -p "$work"
# The shipped default with this test's own status socket (tests may run in parallel).
cfg=$work/default.toml
sed "s|^socket = .*|socket = \"$work/status.sock\"|" "$src/config/default.toml" > "$cfg"
"$orientd" check-config "$cfg" > /dev/null
fail() { echo "FAIL: $*" >&2; exit 1; }
counter() { awk -v k="$1" '$2 == k {print $3}' "$2"; }
# Waits at most $2 s for daemon $1 to exit and returns its status. A daemon still running then is
# a hang: each thread's name, state and kernel wait channel (and, with gdb installed, every
# thread's stack) go to the log before it is killed, so the failure says where it stuck.
wait_exit() {
  local pid=$1 limit=$2 i
  for i in $(seq $((limit * 10))); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    echo "daemon $pid still running ${limit} s after the signal; its threads:"
    for t in /proc/"$pid"/task/*; do
      echo "  $(cat "$t/comm" 2>/dev/null) state $(awk '{print $3}' "$t/stat" 2>/dev/null) wchan $(cat "$t/wchan" 2>/dev/null)"
    done
    command -v gdb > /dev/null && timeout 60 gdb -p "$pid" -batch -ex "thread apply all bt" 2>&1 | grep -E "^Thread|^#" | head -80
    kill -9 "$pid"
  fi
  wait "$pid"
}

# Sends SIG$2 to daemon $1 and requires exit 0 within 1 s; the time is left in $ms.
stop_within_1s() {
  local pid=$1 sig=$2 when=$3 rc=0 t0 t1
  t0=$(date +%s%N)
  kill -"$sig" "$pid"
  wait_exit "$pid" 20 || rc=$?
  t1=$(date +%s%N)
  ms=$(((t1 - t0) / 1000000))
  [ $rc = 0 ] || fail "exit code $rc after SIG$sig $when"
  [ $ms -lt 1000 ] || fail "took $ms ms to exit after SIG$sig $when"
}

echo "--- 1. frames on stdout"
"$orientd" run --config "$cfg" --duration 5 --quiet > "$work/frames.log"
cycles=$(counter output_cycles "$work/frames.log")
for id in 180 181 182 183 184 185 186; do
  n=$(grep -c " out $id#" "$work/frames.log" || true)
  [ "$n" = "$cycles" ] || fail "frame $id: $n lines for $cycles cycles"
done
grep -Eq '^\([0-9]+\.[0-9]{6}\) out 180#[0-9A-F]{16}$' "$work/frames.log" || fail "frame lines not in candump -L form"
echo "$cycles cycles, 7 frames each"
# can-decode: every set valid; a capture cut mid-set at both ends counts two cut sets, not damage.
grep " out 18" "$work/frames.log" > "$work/capture.log"
d=$("$orientd" can-decode "$work/capture.log") || fail "can-decode: $d"
grep -q " $cycles output sets valid, 0 invalid or incomplete, 0 cut" <<< "$d" || fail "can-decode: $d"
sed '1,2d;$d' "$work/capture.log" > "$work/cut.log"
d=$("$orientd" can-decode "$work/cut.log") || fail "can-decode of a cut capture: $d"
grep -q " $((cycles - 2)) output sets valid, 0 invalid or incomplete, 2 cut" <<< "$d" || fail "can-decode of a cut capture: $d"
# A frame lost inside the capture is damage.
sed '9d' "$work/capture.log" > "$work/lost.log"
if d=$("$orientd" can-decode "$work/lost.log"); then fail "can-decode accepted a set with a lost frame: $d"; fi
grep -q " 1 invalid or incomplete" <<< "$d" || fail "can-decode of a lost frame: $d"
# The DBC's reading of every set agrees with the codec's; a DBC with a wrong factor does not.
d=$("$orientd" can-decode "$work/capture.log" --dbc "$src/docs/orientd.dbc") || fail "can-decode --dbc: $d"
grep -q "dbc: $cycles sets decoded again .* 0 signal mismatches" <<< "$d" || fail "can-decode --dbc: $d"
sed 's/SG_ OmegaX : 8|28@1- (0.005,0)/SG_ OmegaX : 8|28@1- (0.006,0)/' "$src/docs/orientd.dbc" > "$work/wrong.dbc"
if d=$("$orientd" can-decode "$work/capture.log" --dbc "$work/wrong.dbc"); then fail "a wrong DBC passed: $d"; fi
grep -q "first: ORIENTD_RATE_XY.OmegaX" <<< "$d" || fail "the wrong DBC factor was not named: $d"
echo "can-decode: $cycles sets valid; cut edges and a lost frame told apart; the DBC decodes every set alike"

echo "--- 2. record, then replay byte for byte"
# A 20 ms input guard: on a loaded stock kernel (parallel tests, sanitizers) a FIFO thread's
# wake-up can be ms late, and an input that misses its cycle makes live and replay differ (it is
# counted as late_inputs; the 1 ms default is for the machine the daemon runs on alone).
rcfg=$work/record.toml
sed 's/^duration_s = 30.0 .*/duration_s = 30.0\ninput_guard_s = 0.02/' "$cfg" > "$rcfg"
grep -q "^input_guard_s = 0.02" "$rcfg" || fail "could not set input_guard_s"
"$orientd" run --config "$rcfg" --duration 15 --record "$work/rec" --no-frames --quiet > "$work/run.log"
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
"$orientd" run --config "$cfg" --duration 120 --no-frames > "$work/term.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  grep -q "^# orientd .* 3\.0 s" "$work/term.log" 2>/dev/null && break
  sleep 0.1
done
grep -q "^# orientd" "$work/term.log" || { kill -9 $pid; fail "daemon never reported status"; }
stop_within_1s $pid TERM "during operation"
grep -q "^# orientd final .*stopped by SIGTERM" "$work/term.log" || fail "no final status line"
# The shipped kind has no window M: the status line names it where the joint kind shows M.
grep -qE "^# orientd .* s \| (none|predict|gyro|single) kalman \|" "$work/term.log" || fail "status line does not name the kalman kind"
echo "exit 0 in $ms ms: $(grep '^# orientd final' "$work/term.log")"

echo "--- 3b. SIGTERM and SIGINT during start-up (a 2 h run takes tens of seconds to simulate)"
for sig in TERM INT; do
  "$orientd" run --config "$cfg" --duration 7200 --no-frames > "$work/start-$sig.log" 2>&1 &
  pid=$!
  for _ in $(seq 100); do grep -q "simulating 7200 s" "$work/start-$sig.log" 2>/dev/null && break; sleep 0.05; done
  grep -q "simulating 7200 s" "$work/start-$sig.log" || { kill -9 $pid; fail "no start-up line: $(cat "$work/start-$sig.log")"; }
  sleep 0.3
  stop_within_1s $pid $sig "during start-up"
  grep -q "SIG$sig during start-up: stopped before the run began" "$work/start-$sig.log" || fail "no start-up stop line: $(cat "$work/start-$sig.log")"
  ! grep -q "sensor data simulated" "$work/start-$sig.log" || fail "the simulation finished before SIG$sig: the test did not test start-up"
  echo "SIG$sig during start-up: exit 0 in $ms ms"
done

echo "--- 4. status socket and SIGHUP"
"$orientd" run --config "$cfg" --duration 60 --no-frames --quiet > "$work/st.log" 2> "$work/st.err" &
pid=$!
for _ in $(seq 600); do [ -S "$work/status.sock" ] && break; sleep 0.1; done
sleep 4
"$orientd" status --socket "$work/status.sock" > "$work/status.txt" || { kill -9 $pid; fail "orientd status failed"; }
for want in "orientd: healthy" "estimator kalman" "sensor 1" "lambda" "send - t_j" "gyro_edges" "cond4_fail"; do
  grep -q "$want" "$work/status.txt" || { kill -9 $pid; fail "status text lacks '$want'"; }
done
"$orientd" status --socket "$work/status.sock" --json > "$work/status.json"
grep -q '"healthy": true' "$work/status.json" || { kill -9 $pid; fail "status JSON not healthy"; }
grep -q '"runtime_counters": {"gyro_edges": [1-9]' "$work/status.json" || { kill -9 $pid; fail "status JSON lacks counters"; }
# The kalman kind has no prediction window: null, not 0; the noise it measures is in the calibration.
grep -q '"window": null' "$work/status.json" || { kill -9 $pid; fail "status JSON: the kalman kind's window is not null"; }
grep -Eq '"noise_variance_ratio": [0-9.]+}.*"noise_measured_s": [0-9]' "$work/status.json" || { kill -9 $pid; fail "status JSON lacks the measured noise"; }
# 4 s in, too few pairs to measure the trackers' slow error: null, and the text says so.
grep -q '"tracker_slow_sigma_measured_arcsec": null' "$work/status.json" || { kill -9 $pid; fail "status JSON: the slow error is not null 4 s in"; }
grep -q "slow error not measured yet" "$work/status.txt" || { kill -9 $pid; fail "status text lacks the slow error's line"; }
sed -i "s/^seed = .*/seed = 9/" "$cfg"
printf '\n[persist]\ninterval_s = 5.0\n' >> "$cfg"
kill -HUP $pid
sleep 1
grep -q "SIGHUP: persist.interval_s = 5.0 applied" "$work/st.err" || { kill -9 $pid; cat "$work/st.err"; fail "SIGHUP did not apply persist.interval_s"; }
grep -q "SIGHUP: sim.seed changed but is fixed at start-up: refused" "$work/st.err" || { kill -9 $pid; fail "SIGHUP did not refuse sim.seed"; }
kill -TERM $pid
wait_exit $pid 20 || fail "daemon did not exit 0 after SIGHUP and SIGTERM (above: where it stuck if it hung)"
echo "status: $(head -1 "$work/status.txt"); SIGHUP: $(grep 'reloaded' "$work/st.err")"

echo "--- 5. calibration saved, restored at the next start; a corrupt file is one warning"
pcfg=$work/persist.toml
sed "s|^socket = .*|socket = \"$work/status5.sock\"|" "$src/config/default.toml" > "$pcfg"
printf '\n[persist]\nenabled = true\npath = "%s/cal.state"\ninterval_s = 2.0\n' "$work" >> "$pcfg"
# The joint kind first (the default is the kalman kind): its state, then the kalman kind's below.
"$orientd" run --config "$pcfg" --set estimator.kind=joint --duration 8 --no-frames --quiet > "$work/p1.log" 2> "$work/p1.err"
grep -q "no saved calibration" "$work/p1.err" || fail "first start did not report a missing state file"
grep -q "^orientd-state 2" "$work/cal.state" || fail "no state file written"
grep -q "# calibration saved [1-9]" "$work/p1.log" || fail "no save reported"
"$orientd" run --config "$pcfg" --set estimator.kind=joint --duration 2 --no-frames --quiet > "$work/p2.log" 2> "$work/p2.err"
grep -q "calibration restored from $work/cal.state" "$work/p2.err" || fail "calibration not restored: $(cat "$work/p2.err")"
# The kalman kind restores the same state (k, b, Λ are the same quantities), saves its own, and
# the next kalman start restores that.
cp "$work/cal.state" "$work/cal.joint"
"$orientd" run --config "$pcfg" --set estimator.kind=kalman --duration 8 --no-frames --quiet > "$work/k1.log" 2> "$work/k1.err"
grep -q "calibration restored from $work/cal.state" "$work/k1.err" || fail "kalman: joint's calibration not restored: $(cat "$work/k1.err")"
grep -q "# calibration saved [1-9]" "$work/k1.log" || fail "kalman: no save reported"
! cmp -s "$work/cal.state" "$work/cal.joint" || fail "kalman: the state file is still the joint kind's"
# The kalman kind measures the rate sensors' noise in flight and keeps it with the calibration.
grep -Eq "^rate_noise [^ ]+ [^ ]+ [^ ]+ [1-9]" "$work/cal.state" || fail "kalman: no measured noise saved: $(grep rate_noise "$work/cal.state")"
"$orientd" run --config "$pcfg" --set estimator.kind=kalman --duration 2 --no-frames --quiet > "$work/k2.log" 2> "$work/k2.err"
grep -q "calibration restored from $work/cal.state" "$work/k2.err" || fail "kalman: its own calibration not restored: $(cat "$work/k2.err")"
grep -q "rate-sensor noise .* over [1-9]" "$work/k2.err" || fail "kalman: the measured noise not restored: $(cat "$work/k2.err")"
echo "persist (kalman): $(grep "calibration restored" "$work/k2.err")"
head -c 100 /dev/urandom > "$work/cal.state"
"$orientd" run --config "$pcfg" --duration 2 --no-frames --quiet > "$work/p3.log" 2> "$work/p3.err" || fail "corrupt state stopped the daemon"
grep -q "warning: ignoring $work/cal.state" "$work/p3.err" || fail "corrupt state not reported: $(cat "$work/p3.err")"
[ "$(grep -c "cal.state" "$work/p3.err")" = 1 ] || fail "more than one message about the corrupt state"
echo "persist: $(cat "$work/p2.err" | head -1); corrupt: $(head -1 "$work/p3.err")"

echo "--- 6. io.trigger = gpio without the chip: refused at start-up with one line"
gcfg=$work/gpio.toml
sed "s|^socket = .*|socket = \"$work/status6.sock\"|" "$src/config/default.toml" > "$gcfg"
printf '\n[gpio]\nchip = "/dev/orientd-no-such-gpiochip"\nline = 3\n' >> "$gcfg"
sed -i 's/^trigger = "timer"/trigger = "gpio"/' "$gcfg"
grep -q '^trigger = "gpio"' "$gcfg" || fail "could not set io.trigger in the test config"
if "$orientd" run --config "$gcfg" --duration 2 --no-frames --quiet > "$work/g.log" 2> "$work/g.err"; then fail "started without its GPIO chip"; fi
grep -q 'io.trigger = "gpio": cannot open GPIO chip /dev/orientd-no-such-gpiochip: No such file or directory' "$work/g.err" ||
  fail "unclear GPIO error: $(cat "$work/g.err")"
echo "gpio: $(cat "$work/g.err")"

echo "--- 7. command-line typos: the nearest flag or sub-command, and the list of sub-commands"
if "$orientd" run --duraton 5 > /dev/null 2> "$work/typo1.err"; then fail "a mistyped flag was accepted"; fi
grep -q -- "--duraton: did you mean --duration?" "$work/typo1.err" || fail "no suggestion for --duraton: $(cat "$work/typo1.err")"
if "$orientd" replya > /dev/null 2> "$work/typo2.err"; then fail "a mistyped sub-command was accepted"; fi
grep -q "replya: did you mean replay?" "$work/typo2.err" || fail "no suggestion for replya: $(cat "$work/typo2.err")"
grep -q "sub-commands: .*run.*check-config" "$work/typo2.err" || fail "no list of sub-commands: $(cat "$work/typo2.err")"
"$orientd" check-config "$cfg" 2>&1 > /dev/null | grep -q "^$cfg: valid" || fail "check-config did not say the file is valid"
echo "typos: $(head -1 "$work/typo1.err") / $(grep 'did you mean' "$work/typo2.err")"
