#!/usr/bin/env bash
# The GPIO trigger on Debian's real kernel under QEMU: gpio-sim (built for that kernel by
# scripts/vm/build-gpio-sim) provides a real GPIO character device; a stimulus toggles its line at
# 700 Hz; orientd (io.trigger = "gpio", libgpiod 1.6) takes each rising edge's kernel timestamp as
# the sample time and sends its output sets on vcan0. Passes when every stimulus edge became a
# sample (none lost, none read twice), the pause in the stimulus showed as "trigger lost" in
# status and cleared when edges returned, and the output kept 10 Hz with every set valid.
# Emulated timing jitter is milliseconds: this checks function and counts, not latency.
#   tests/vm/gpio_trigger_test.sh ORIENTD WORKDIR SOURCEDIR
set -euo pipefail
orientd=$1; work=$2; src=$3
mkdir -p "$work"; work=$(realpath "$work")
fail() { echo "FAIL: $*" >&2; exit 1; }
kver=$(apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-[0-9]/ { sub("linux-image-", "", $2); print $2; exit }')
ko=$("$src/scripts/vm/build-gpio-sim" "$kver" "$src/build/vm/gpio-sim-$kver" | tail -1)
cc -O2 -Wall -Wextra -Werror -o "$work/gpio_stimulus" "$src/tests/vm/gpio_stimulus.c"
cfg=$work/vm.toml
sed -e 's/^output = "stdout".*/output = "can"/' -e 's/^trigger = "timer".*/trigger = "gpio"/' -e 's/^cpu = 1/cpu = 0/' \
  -e 's|^socket = .*|socket = "/tmp/orientd.sock"|' "$src/config/default.toml" > "$cfg"
printf '\n[can]\ninterface = "vcan0"\n\n[gpio]\nchip = "/dev/gpiochip0"\nline = 0\ntimeout_s = 0.2\n' >> "$cfg"
grep -q '^trigger = "gpio"' "$cfg" || fail "could not set io.trigger"
"$orientd" check-config "$cfg" > /dev/null
EXTRA_MODS=fs/configfs/configfs.ko "$src/scripts/vm/boot-initramfs" "$work" "$src/tests/vm/gpio_trigger_init.sh" \
  "$orientd:/usr/bin/orientd" "$cfg:/etc/orientd/vm.toml" "$work/gpio_stimulus:/usr/bin/gpio_stimulus" "$ko:/mods/gpio-sim.ko" \
  "/usr/bin/chrt:/usr/bin/chrt" > "$work/console.log" 2>&1 || true
c=$(tr -d '\r' < "$work/console.log" | grep -ao 'VM.*' || true)
echo "$c"
grep -q "^VM-TEST-END" <<< "$c" || fail "the guest did not finish (console in $work/console.log)"
grep -q "^VM: orientd exit 0" <<< "$c" || fail "orientd did not exit 0 in the guest"
counter() { sed -nE "s/^VM: #   $1 +([0-9]+).*/\1/p" <<< "$c" | head -1; }
made=$(sed -nE 's/^VM: phase [12]: gpio_stimulus: ([0-9]+) rising edges.*/\1/p' <<< "$c" | awk '{s += $1} END {print s + 0}')
edges=$(counter gyro_edges); fails=$(counter gyro_read_failures); drops=$(counter gyro_ring_drops)
timeouts=$(counter trigger_timeouts); errors=$(counter trigger_errors); cycles=$(counter output_cycles)
echo "stimulus made $made edges; orientd: $edges edges, $fails read failures, $drops ring drops, $timeouts timeouts, $errors errors, $cycles cycles"
[ "$made" -ge 5600 ] || fail "the stimulus made only $made edges"
[ "$edges" = "$made" ] || fail "$made edges made but $edges taken (lost or duplicated)"
[ "$fails" = 0 ] && [ "$drops" = 0 ] && [ "$errors" = 0 ] || fail "samples lost after the edge"
[ "$timeouts" -gt 0 ] || fail "the pause was not seen as trigger timeouts"
grep -q "^VM: paused: .*UNHEALTHY: trigger lost" <<< "$c" || fail "status did not report the trigger loss"
grep -q "^VM: edges back: orientd: healthy" <<< "$c" || fail "status did not recover when edges returned"
line=$(grep -m1 "^VM: can-decode:" <<< "$c")
valid=$(sed -E 's/.* ([0-9]+) output sets valid.*/\1/' <<< "$line")
grep -q " 0 invalid or incomplete, .* 0 counter gaps" <<< "$line" || fail "damaged or lost output sets: $line"
[ "$valid" = "$cycles" ] && [ "$valid" -ge 135 ] || fail "$cycles sets sent, $valid valid on vcan0 (want ≥ 135 in 14 s)"
echo "gpio_trigger_test: $edges of $made edges at 700 Hz taken, trigger loss reported and cleared, $valid valid output sets on vcan0"
