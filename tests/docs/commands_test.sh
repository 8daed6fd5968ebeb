#!/usr/bin/env bash
# Every command in the README's and docs/quickstart.md's ```sh blocks, run as written on a build
# tree, with its output checked against the figures those pages promise. A command the pages
# gain without a check here fails the test, so the pages and this test cannot drift apart.
#   tests/docs/commands_test.sh BUILD_DIR WORK_DIR SOURCE_DIR
# "As written", durations included, with two substitutions, each for a stated reason:
#   - `build/release/` (and `--preset release`) is the build tree under test, and `/tmp/` is
#     WORK_DIR/tmp/, so parallel test runs do not share files (the commands run in WORK_DIR);
#   - `scripts/demo` runs the tree's daemon (ORIENTD_DEMO_BUILD) instead of installing and building.
# Commands that are not run say why (the suite itself, the package build, a benchmark).
# `orientd status --json` is asked of a daemon this test starts on the default socket.
set -euo pipefail
build=$(cd "$1" && pwd) work=$2 src=$(cd "$3" && pwd)
rm -rf "$work" && mkdir -p "$work/tmp"
work=$(cd "$work" && pwd)
# The commands run from a folder that looks like the repository's root (its docs/, config/ and
# scripts/ linked in), so files they write by default (latency.json, capture.log) land here.
for d in docs config scripts; do ln -s "$src/$d" "$work/$d"; done
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
daemon_pid=""
trap '[ -z "$daemon_pid" ] || kill "$daemon_pid" 2> /dev/null || true' EXIT  # never leave a daemon behind

# The ```sh blocks of a page, one command per line (continuations joined, trailing comments cut).
commands_of() {
  awk '/^```sh$/ {on = 1; next} /^```/ {on = 0} on' "$1" |
    sed -E 's/[[:space:]]+#[[:space:]].*$//' |
    awk '{ if (sub(/\\$/, "")) { acc = acc $0; next } print acc $0; acc = "" }' |
    sed -E 's/[[:space:]]+/ /g; s/^ //; s/ $//' | grep -v '^$'
}

ran=0 skipped=0
demo_checked=""
rms_axes() {  # rms_axes REPORT PHASE KIND -> "x y z" of that phase's attitude or rate row
  awk -v p="$2" -v k="$3" '$1 == "phase" {cur = $2} cur == p && $1 == k {print $5, $7, $9; exit}' <<< "$1"
}
within() {  # within VALUES LO HI WHAT
  for v in $1; do
    awk -v v="$v" -v lo="$2" -v hi="$3" 'BEGIN {exit !(v >= lo && v <= hi)}' || fail "$4: $v outside [$2, $3] (all: $1)"
  done
}
counter() { sed -nE "s/^#   $1 +([0-9]+).*/\1/p" <<< "$2" | head -1; }

check() {
  local page=$1 cmd=$2 run out
  # /tmp/ first: the build tree's own path may contain it (a clone under /tmp).
  run=${cmd//\/tmp\//$work/tmp/}
  run=${run//build\/release\//$build/}
  run=${run//--preset release/$build}
  echo "--- $page: $cmd"
  # The demo on a second page (the README's first line) is the same 180 s run: once. (Other
  # repeated commands run again: they act on what the page's commands before them wrote.)
  if [ "$cmd" = scripts/demo ] && [ -n "$demo_checked" ]; then echo "    the same demo as on $demo_checked: checked there"; return; fi
  [ "$cmd" != scripts/demo ] || demo_checked=$page
  case "$cmd" in
    "scripts/test")
      echo "    not run: it is the suite this test is part of"; skipped=$((skipped + 1)); return ;;
    "scripts/build-deb"*)
      echo "    not run: the deb stage (tests/deploy/deb_test.sh) builds, installs and removes the package"; skipped=$((skipped + 1)); return ;;
    "scripts/bench-ring"*)
      echo "    not run: a benchmark (docs/benchmarks.md); its figures are measured, not asserted"; skipped=$((skipped + 1)); return ;;
    *" status --json")
      # It asks a running daemon on the built-in default's socket: start one, as a user would
      # in another terminal (no other test uses that socket).
      "$build/daemon/orientd" run --duration 15 --no-frames --quiet > "$work/status-daemon.log" 2>&1 &
      daemon_pid=$!
      # Until it answers and its threads run (before the first cycle it says "starting").
      for _ in $(seq 100); do "$build/daemon/orientd" status 2> /dev/null | grep -q "^orientd: healthy" && break; sleep 0.1; done ;;
    "scripts/demo")
      run="ORIENTD_DEMO_BUILD=$build scripts/demo" ;;
  esac
  ran=$((ran + 1))
  local t0=$SECONDS
  out=$(bash -c "$run" 2>&1) || fail "exit $? from: $run"$'\n'"$out"
  local took=$((SECONDS - t0))
  case "$cmd" in
    "scripts/demo")
      grep -q "^# orientd final .*stopped by duration; healthy throughout" <<< "$out" || fail "demo: no healthy final line"$'\n'"$out"
      # 180 s, a status line every 5 s, and the final one
      [ "$(grep -c '^# orientd ' <<< "$out")" -le 38 ] || fail "demo: a status line more often than every 5 s"
      grep -q "^# counters: [0-9]* of [0-9]* nonzero" <<< "$out" || fail "demo: no nonzero-counter summary"
      local row
      grep -q "^#   start-up " <<< "$out" || fail "demo: no start-up row in the phase table"$'\n'"$out"
      # The README's good figures (the kalman kind, the shipped default): pointing near the
      # paper's 2" (up to 3x: Lambda about tracker 1's boresight is still converging in the first
      # minute) and the rate under 1 "/s per axis (up to 3 "/s; the paper's 12 "/s is the joint
      # kind's), the manoeuvre within its 20" and 18 "/s (rate up to 25 "/s per axis).
      row=$(grep "^#   steady pointing " <<< "$out") || fail "demo: no steady-pointing row (30-60 s)"$'\n'"$out"
      within "$(awk '{print $6, $8, $10}' <<< "$row")" 0.2 6 "demo steady attitude"
      within "$(awk '{print $11, $13, $15}' <<< "$row")" 0.1 3 "demo steady rate"
      row=$(grep "^#   manoeuvre " <<< "$out") || fail "demo: no manoeuvre row (60-140 s)"$'\n'"$out"
      within "$(awk '{print $5, $7, $9}' <<< "$row")" 1 20 "demo manoeuvre attitude"
      within "$(awk '{print $10, $12, $14}' <<< "$row")" 5 25 "demo manoeuvre rate"
      row=$(grep "^#   after it " <<< "$out") || fail "demo: no after-it row (140-180 s)"$'\n'"$out"
      within "$(awk '{print $6, $8, $10}' <<< "$row")" 0.2 15 "demo attitude after the manoeuvre"
      [ "$(grep -vc '^(' <<< "$out")" -le 100 ] || fail "demo: more than two screens of output without --frames" ;;
    "cmake --build"*)
      [ -x "$build/sim/orientd-sim" ] && [ -x "$build/sim/orientd-eval" ] || fail "the tools were not built" ;;
    *orientd-sim*)
      grep -qE "^orientd-sim: slew 400 s seed 1 -> .* \(279984 gyro, [0-9]+ tracker rows\)" <<< "$out" || fail "orientd-sim: $out" ;;
    *" replay "*"/tmp/rec/"*)
      grep -qE "orientd replay: 601 outputs \(predict [0-9]+, gyro [0-9]+, single 0, none 12\)" <<< "$out" ||
        fail "replay of the 60 s recording: $out" ;;
    *" replay "*)
      grep -qE "orientd replay: 4002 outputs \(predict [0-9]+, gyro [0-9]+, single 0, none [0-9]+\)" <<< "$out" ||
        fail "replay of the simulated 400 s: $out" ;;
    "cmp "*)
      grep -q "^replay identical$" <<< "$out" || fail "replay differs from the live run: $out" ;;
    *"orientd-eval"*"/tmp/s/"*)
      grep -qE "^outputs 4002 +matched 4001 of 4001 expected" <<< "$out" || fail "eval (sim): not every output matched"$'\n'"$out"
      within "$(rms_axes "$out" slew attitude)" 2 20 "slew attitude per axis (quickstart: 5.7-11.6\")"
      within "$(rms_axes "$out" slew rate)" 3 25 "slew rate per axis (quickstart: 6.6-18.1 \"/s)"
      within "$(rms_axes "$out" after attitude)" 0.5 8 "after-slew attitude per axis"
      grep -q "^phase before .*no output with a source after --skip" <<< "$out" || fail "the skipped phase is not said to be empty"
      ! command -v gnuplot >/dev/null || [ -s "$work/tmp/s/fig.png" ] || fail "no plot written" ;;
    *"orientd-eval"*"/tmp/rec/"*)
      # quickstart: "matched 601 of 601 expected ... no source 12"; from 30 s, the manoeuvre:
      # attitude about 5-25" per axis, rate 5-20 "/s per axis
      grep -qE "^outputs 601 +matched 601 of 601 expected .* no source 12 \(not in the statistics\)" <<< "$out" ||
        fail "eval (recording): $out"
      local n; n=$(awk '$1 == "phase" && $2 == "all" {sub("n=", "", $3); print $3}' <<< "$out")
      [ "$n" -ge 295 ] && [ "$n" -le 301 ] || fail "eval --skip 30 of a 60 s recording left $n outputs, not the last 30 s"
      within "$(rms_axes "$out" all attitude)" 3 25 "recording attitude during the manoeuvre"
      within "$(rms_axes "$out" all rate)" 3 20 "recording rate during the manoeuvre" ;;
    *"check-config"*)
      grep -q "config/default.toml: valid" <<< "$out" || fail "check-config: $out" ;;
    *" run "*"--record"*)
      grep -q "stopped by duration" <<< "$out" || fail "record run: $out"
      [ -s "$work/tmp/rec/gyro.csv" ] && [ -s "$work/tmp/rec/truth.csv" ] && [ -s "$work/tmp/rec/config.toml" ] || fail "recording incomplete"
      late_inputs=$(counter late_inputs "$out")
      late_inputs=${late_inputs:-0} ;;
    *" run "*"capture.log")
      local f=${cmd##*> }; f=${f//\/tmp\//$work/tmp/}
      [ "$(grep -c ' out 18[0-6]#' "$f")" -ge 700 ] || fail "capture $f: fewer than 100 output sets" ;;
    *" latency "*)
      grep -q "^what each histogram measures" <<< "$out" || fail "latency: no explanation of the histograms"$'\n'"$out"
      grep -q "^report: " <<< "$out" || fail "latency: no report"
      if [[ " $cmd " == *" --cyclictest-output "* ]]; then  # the late sends beside the bare thread's
        grep -Eq "^sends later than [0-9]+ us after t_j: [0-9]+ of [0-9]+; cyclictest_output wake-ups as late: [0-9]+ of [0-9]+$" <<< "$out" ||
          fail "latency --cyclictest-output: no count of late sends beside cyclictest's"$'\n'"$out"
      fi
      # no negative latency: every histogram's minimum (column 3) is >= 0
      awk '$2 ~ /^[0-9]+$/ && NF == 7 && $3 < 0 {print; bad = 1} END {exit bad}' <<< "$out" || fail "a negative latency" ;;
    *"can-decode"*"--dbc"*)
      grep -qE "can-decode: [0-9]+ lines, [0-9]+ output sets valid, 0 invalid or incomplete" <<< "$out" || fail "can-decode: $out"
      grep -qE "dbc: [0-9]+ sets decoded again with docs/orientd.dbc, 0 signal mismatches" <<< "$out" || fail "can-decode dbc: $out" ;;
    *"can-decode"*"--print")
      grep -qE "^set +[0-9]+ t_j [0-9.]+ flags 0x[0-9a-f]+ source (predict|gyro|single) M [0-9]+ q \[" <<< "$out" ||
        fail "can-decode --print: no decoded set with a source"$'\n'"$(head -5 <<< "$out")" ;;
    *" status --json")
      grep -qE '^\{"healthy": true, "unhealthy_reason": "", "uptime_s": [0-9.]+, "cycles": [0-9]+, "source": "' <<< "$out" ||
        fail "status --json: $out"
      grep -q '"calibration": {"sensor1": {"scale_per_rad_s": ' <<< "$out" || fail "status --json: no calibration"
      wait "$daemon_pid" || fail "the daemon asked for its status exited non-zero"
      daemon_pid="" ;;
    *)
      fail "no check for this command: add one to tests/docs/commands_test.sh" ;;
  esac
  echo "    ok ($took s)"
}

for page in docs/quickstart.md README.md; do
  mapfile -t cmds < <(commands_of "$src/$page")
  [ ${#cmds[@]} -gt 0 ] || fail "$page has no sh commands"
  for c in "${cmds[@]}"; do
    late_inputs=0
    check "$page" "$c"
    # The replay after a record is identical only when no input was late (the pages say so).
    if [[ $c == *" run "*"--record"* && $late_inputs != 0 ]]; then
      echo "    note: $late_inputs late inputs in this run: a byte-identical replay is not expected"
    fi
  done
done
echo "commands_test: $ran commands run and checked, $skipped not run (reasons above)"
