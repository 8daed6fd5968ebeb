#!/usr/bin/env bash
# Every command in the README's and docs/quickstart.md's ```sh blocks, run as written on a build
# tree, with its output checked against the figures those pages promise. A command the pages
# gain without a check here fails the test, so the pages and this test cannot drift apart.
#   tests/docs/commands_test.sh BUILD_DIR WORK_DIR SOURCE_DIR
# "As written" with three substitutions, each for a stated reason:
#   - `build/release/` (and `--preset release`) is the build tree under test, and `/tmp/` is
#     WORK_DIR/tmp/, so parallel test runs do not share files (the commands run in WORK_DIR);
#   - live runs (`orientd run`, `orientd latency`, `scripts/demo`) last at most 40 s (15 s for
#     latency) instead of the pages' 60–180 s: their per-second figures do not depend on length,
#     and the CI budget does;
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
  # Live runs: at most 40 s (latency 15 s).
  if [[ $run == *" run "* || $run == *" latency "* ]]; then
    local cap=40; [[ $run == *" latency "* ]] && cap=15
    run=$(awk -v cap="$cap" '{for (i = 1; i < NF; ++i) if ($i == "--duration" && $(i + 1) > cap) $(i + 1) = cap; print}' <<< "$run")
  fi
  echo "--- $page: $cmd"
  case "$cmd" in
    "scripts/test")
      echo "    not run: it is the suite this test is part of"; skipped=$((skipped + 1)); return ;;
    "scripts/build-deb")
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
      run="ORIENTD_DEMO_BUILD=$build scripts/demo --duration 40" ;;
  esac
  ran=$((ran + 1))
  out=$(bash -c "$run" 2>&1) || fail "exit $? from: $run"$'\n'"$out"
  case "$cmd" in
    "scripts/demo")
      grep -q "^# orientd final .*stopped by duration; healthy throughout" <<< "$out" || fail "demo: no healthy final line"$'\n'"$out"
      [ "$(grep -c '^# orientd ' <<< "$out")" -le 12 ] || fail "demo: a status line more often than every 5 s"
      grep -q "^# counters: [0-9]* of [0-9]* nonzero" <<< "$out" || fail "demo: no nonzero-counter summary"
      local startup steady
      startup=$(grep "^#   start-up " <<< "$out") || fail "demo: no start-up row in the phase table"$'\n'"$out"
      steady=$(grep "^#   steady pointing " <<< "$out") || fail "demo: no steady-pointing row (30-40 s)"$'\n'"$out"
      # steady pointing from 30 s: attitude per axis within 0.2-15", rate 5-25 "/s per axis
      within "$(awk '{print $6, $8, $10}' <<< "$steady")" 0.2 15 "demo steady attitude"
      within "$(awk '{print $11, $13, $15}' <<< "$steady")" 5 25 "demo steady rate"
      [ "$(grep -vc '^(' <<< "$out")" -le 100 ] || fail "demo: more than two screens of output without --frames" ;;
    "cmake --build"*)
      [ -x "$build/sim/orientd-sim" ] && [ -x "$build/sim/orientd-eval" ] || fail "the tools were not built" ;;
    *orientd-sim*)
      grep -qE "^orientd-sim: slew 400 s seed 1 -> .* \(279984 gyro, [0-9]+ tracker rows\)" <<< "$out" || fail "orientd-sim: $out" ;;
    *" replay "*)
      grep -qE "orientd replay: [0-9]+ outputs \(predict [0-9]+, gyro [0-9]+, single [0-9]+, none [0-9]+\)" <<< "$out" ||
        fail "replay: $out" ;;
    "cmp "*)
      grep -q "^replay identical$" <<< "$out" || fail "replay differs from the live run: $out" ;;
    *"orientd-eval"*"/tmp/s/"*)
      grep -qE "^outputs 4002 +matched 4001 of 4001 expected" <<< "$out" || fail "eval (sim): not every output matched"$'\n'"$out"
      within "$(rms_axes "$out" slew attitude)" 5 20 "slew attitude per axis (quickstart: 9-12.5\")"
      within "$(rms_axes "$out" slew rate)" 10 25 "slew rate per axis (quickstart: 14-17.3 \"/s)"
      within "$(rms_axes "$out" after attitude)" 0.5 8 "after-slew attitude per axis"
      grep -q "^phase before .*no output with a source after --skip" <<< "$out" || fail "the skipped phase is not said to be empty"
      ! command -v gnuplot >/dev/null || [ -s "$work/tmp/s/fig.png" ] || fail "no plot written" ;;
    *"orientd-eval"*"/tmp/rec/"*)
      grep -qE "^outputs 401 +matched 401 of 401 expected .* no source [0-9]+ \(not in the statistics\)" <<< "$out" ||
        fail "eval (recording): $out"
      local n; n=$(awk '$1 == "phase" && $2 == "all" {sub("n=", "", $3); print $3}' <<< "$out")
      [ "$n" -ge 95 ] && [ "$n" -le 101 ] || fail "eval --skip 30 of a 40 s recording left $n outputs, not the last 10 s"
      within "$(rms_axes "$out" all attitude)" 1 40 "recording attitude during the manoeuvre"
      within "$(rms_axes "$out" all rate)" 5 35 "recording rate during the manoeuvre" ;;
    *"check-config"*)
      grep -q "config/default.toml: valid" <<< "$out" || fail "check-config: $out" ;;
    *" run "*"--record"*)
      grep -q "stopped by duration" <<< "$out" || fail "record run: $out"
      [ -s "$work/tmp/rec/gyro.csv" ] && [ -s "$work/tmp/rec/truth.csv" ] && [ -s "$work/tmp/rec/config.toml" ] || fail "recording incomplete"
      late_inputs=$(counter late_inputs "$out")
      late_inputs=${late_inputs:-0} ;;
    *" run "*"capture.log")
      local f=${cmd##*> }; f=${f//\/tmp\//$work/tmp/}
      [ "$(grep -c ' out 18[0-5]#' "$f")" -ge 600 ] || fail "capture $f: fewer than 100 output sets" ;;
    *" latency "*)
      grep -q "^what each histogram measures" <<< "$out" || fail "latency: no explanation of the histograms"$'\n'"$out"
      grep -q "^report: " <<< "$out" || fail "latency: no report"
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
  echo "    ok"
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
