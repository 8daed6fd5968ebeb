#!/usr/bin/env bash
# The whole hardware path on Debian's real kernel under QEMU. gpio-sim (built for that kernel by
# scripts/vm/build-gpio-sim) provides a real GPIO character device; a stimulus toggles its line at
# 350 Hz (see below); orientd (io.trigger = "gpio", libgpiod 1.6) takes each rising edge's kernel timestamp as
# the sample time. Both star trackers and the flight computer's time sync arrive on vcan0 from
# `orientd feed-trackers` (io.trackers = "can", tracker_link.time = "fc_time"); output and
# housekeeping sets go out on vcan0. Passes when every stimulus edge became a sample (none lost,
# none read twice), the pause in the stimulus showed as "trigger lost" in status and cleared when
# edges returned, the output kept 10 Hz with every set valid, the housekeeping set came at 1 Hz,
# every tracker result was used, hostile tracker frames and a select-mode command were counted,
# and the decoded output agrees with the simulated truth.
# Emulated timing jitter is milliseconds: this checks function, counts and values, not latency.
# The rate sensors run at 350 Hz here, not the flight 700 Hz: under TCG one rising edge through
# gpio-sim, the line's IRQ thread and the daemon's acquisition costs about 1.2 ms of the guest's
# one CPU in the kernel (measured: 91 % busy at 700 Hz with 30 % of the stimulus's periods woken
# late, and the daemon's supervisor, the status client and the tracker feed starved by the
# real-time threads; 2-4 % late at 350 Hz). Latency at 700 Hz is measured natively (orientd latency).
# An arm64 ORIENTD runs the same on Debian's arm64 kernel (VM_ARCH=arm64, qemu-system-aarch64
# -M virt; VM_KERNEL_FLAVOUR=rt-arm64 for PREEMPT_RT), gpio-sim and the stimulus cross-built.
#   tests/vm/gpio_trigger_test.sh ORIENTD WORKDIR SOURCEDIR
set -euo pipefail
orientd=$1; work=$2; src=$3
mkdir -p "$work"; work=$(realpath "$work")
fail() { echo "FAIL: $*" >&2; exit 1; }
arch=amd64 cc=cc host_orientd=("$orientd") pkg_arch=""
case "$(file -bL "$orientd")" in
  *aarch64*) arch=arm64 cc=aarch64-linux-gnu-gcc host_orientd=(qemu-aarch64 -L / "$orientd") pkg_arch=":arm64" ;;
esac
export VM_ARCH=$arch
flavour=${VM_KERNEL_FLAVOUR:-$arch}
kver=$(apt-cache depends "linux-image-$flavour$pkg_arch" | awk '/Depends: linux-image-[0-9]/ { sub("linux-image-", "", $2); sub(":.*", "", $2); print $2; exit }')
ko=$("$src/scripts/vm/build-gpio-sim" "$kver" "$src/build/vm/gpio-sim-$kver" "$arch" | tail -1)
"$cc" -O2 -Wall -Wextra -Werror -o "$work/gpio_stimulus" "$src/tests/vm/gpio_stimulus.c"
cfg=$work/vm.toml
# Orbital pointing: a constant rate, so the simulated gyro samples (handed out one per real edge)
# stay consistent with the trackers' truth across the stimulus's pause and its emulated jitter.
sed -e 's/^output = "stdout".*/output = "can"/' -e 's/^trigger = "timer".*/trigger = "gpio"/' -e 's/^cpu = 1/cpu = 0/' \
  -e 's/^trackers = "sim".*/trackers = "can"/' -e 's/^motion = .*/motion = "orbital"/' \
  -e 's|^socket = .*|socket = "/tmp/orientd.sock"|' "$src/config/default.toml" > "$cfg"
gyro_hz=350
printf '\n[gyro]\nnominal_rate_hz = %s.0\nmax_gap_s = %s\n' $gyro_hz "$(awk -v r=$gyro_hz 'BEGIN { print 1.5 / r }')" >> "$cfg"
printf '\n[can]\ninterface = "vcan0"\n\n[gpio]\nchip = "/dev/gpiochip0"\nline = 0\ntimeout_s = 0.2\n' >> "$cfg"
printf '\n[tracker_link]\ncan_interface = "vcan0"\ntime = "fc_time"\n' >> "$cfg"
grep -q '^trigger = "gpio"' "$cfg" && grep -q '^trackers = "can"' "$cfg" || fail "could not set io.trigger / io.trackers"
"${host_orientd[@]}" check-config "$cfg" > /dev/null
EXTRA_MODS=fs/configfs/configfs.ko "$src/scripts/vm/boot-initramfs" "$work" "$src/tests/vm/gpio_trigger_init.sh" \
  "$orientd:/usr/bin/orientd" "$cfg:/etc/orientd/vm.toml" "$src/docs/orientd.dbc:/etc/orientd/orientd.dbc" "$work/gpio_stimulus:/usr/bin/gpio_stimulus" "$ko:/mods/gpio-sim.ko" \
  > "$work/console.log" 2>&1 || true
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
# The daemon runs until 2 s after the stimulus's last edge (≥ 46 s): at 10 Hz, ≥ 450 sets.
[ "$valid" = "$cycles" ] && [ "$valid" -ge 450 ] || fail "$cycles sets sent, $valid valid on vcan0 (want ≥ 450 in ≥ 46 s)"
# Every valid set decoded a second time with docs/orientd.dbc: the same values signal by signal.
dl=$(grep -m1 "^VM: can-decode: dbc:" <<< "$c") || fail "no DBC decode"
grep -q " 0 signal mismatches" <<< "$dl" || fail "the DBC disagrees with the codec: $dl"
dbc_sets=$(sed -E 's/.*dbc: ([0-9]+) sets decoded.*/\1/' <<< "$dl")
[ "$dbc_sets" = $((valid + $(sed -E 's/.*can-decode: ([0-9]+) housekeeping sets valid.*/\1/' <<< "$(grep -m1 "^VM: can-decode: .* housekeeping sets valid" <<< "$c")"))) ] ||
  fail "$dbc_sets sets decoded with the DBC, not every output and housekeeping set"
# The 1 Hz housekeeping set: every one valid, in sequence.
hk=$(grep -m1 "^VM: can-decode: .* housekeeping sets valid" <<< "$c") || fail "no housekeeping summary"
hk_valid=$(sed -E 's/.*can-decode: ([0-9]+) housekeeping sets valid.*/\1/' <<< "$hk")
grep -q " 0 invalid or incomplete, .* 0 counter gaps" <<< "$hk" || fail "damaged or lost housekeeping sets: $hk"
[ "$hk_valid" -ge $((valid / 10 - 3)) ] || fail "$hk_valid housekeeping sets in $valid output cycles (want 1 Hz)"
# Trackers over CAN: every result fed reached the estimator, except those the select-mode
# command left out; the hostile frames were counted.
fed=$(sed -nE 's/^VM: feed: feed-trackers: ([0-9]+) results sent.*/\1/p' <<< "$c")
samples=$(counter tracker_samples); bad=$(counter tracker_bad_frames); incomplete=$(counter tracker_incomplete_sets)
unsynced=$(counter tracker_time_unsynced); mode_dropped=$(counter tracker_mode_dropped); syncs=$(counter time_syncs)
echo "trackers: $fed results fed, $samples read, $bad bad frames, $incomplete incomplete sets, $unsynced unsynced, $mode_dropped left out by mode; $syncs time syncs"
[ -n "$fed" ] && [ "$fed" -ge 60 ] || fail "the feed sent ${fed:-no} results"
[ $((samples + 2)) -ge "$fed" ] || fail "$fed tracker results fed but only $samples read"
# The two short frames are always bad frames. The bad-CRC set counts as a bad frame, or, when a
# real result lands between the cansend calls (each a process start under emulation), as cut
# sets; half a set is always one cut set.
[ "$bad" -ge 2 ] && [ $((bad + incomplete)) -ge 4 ] || fail "the hostile tracker frames were not all counted"
[ "$mode_dropped" -ge 3 ] || fail "select mode (tracker 1 only) left out $mode_dropped results of tracker 2"
grep -q "^VM: mode 1: .*mode tracker1" <<< "$c" || fail "status did not show the selected mode"
sed -nE 's/^VM: (mode 1 for .*)/\1/p' <<< "$c"
# Time syncs are placed at their kernel receive time (SO_TIMESTAMPNS), not when the supervisor reads
# them: none untimed, and the offset the daemon holds is the feed's 1000 s to within the feed's own
# clock-read-to-write time (10 ms allows for emulation).
untimed=$(counter time_sync_untimed)
# A sync read more than 1 s after the kernel received it is not applied, by design
# (daemon/services/can_inputs.cpp), and counted here. On the emulated PREEMPT_RT arm64 board,
# with another test run loading the host, the supervisor (SCHED_OTHER, on the one CPU the edge
# path keeps busy) was once starved that long: 1 of 55 syncs (then still applied at its read
# time, which put the attitude 335″ off). At most one is allowed there; none elsewhere.
allowed_untimed=0
[ "${VM_KERNEL_FLAVOUR:-}" = rt-arm64 ] && allowed_untimed=1
[ "$untimed" -le "$allowed_untimed" ] || fail "$untimed time syncs without a kernel receive time"
off=$(sed -nE 's/^VM: time sync: .*flight computer - daemon ([0-9.-]+) s.*/\1/p' <<< "$c")
echo "time sync: flight computer - daemon ${off:-?} s (fed 1000 s)"
awk -v o="${off:-0}" 'BEGIN { d = o - 1000; exit !(d > -0.010 && d < 0.010) }' || fail "time-sync offset ${off:-missing}, fed 1000 s"
# Values: the decoded output sets against the simulated truth, from 25 s after the first edge (the
# trackers are already on CAN then; the in-flight calibration of the rate sensors' offset and scale
# takes about 25 s) and 3 s after the select period ended, to 1 s before the last (the guest works
# the window out from its clock). A CI run once stretched the select period to 17 s (status
# answers timed it then) and its single-tracker outputs filled the window.
tl=$(grep -m1 "^VM: can-decode: truth:" <<< "$c") || fail "no truth comparison"
read -r ax ay az rate np px py pz < <(sed -E 's/.*attitude RMS ([0-9.]+) ([0-9.]+) ([0-9.]+) arcsec.*rate RMS ([0-9.]+) .*; ([0-9]+) predicted sets: attitude RMS ([0-9.]+) ([0-9.]+) ([0-9.]+) .*/\1 \2 \3 \4 \5 \6 \7 \8/' <<< "$tl")
echo "against truth: attitude RMS $ax $ay $az arcsec, rate RMS $rate arcsec/s; $np predicted sets: $px $py $pz arcsec"
compared=$(sed -E 's/.*truth: ([0-9]+) sets compared.*/\1/' <<< "$tl")
[ "$compared" -ge 100 ] || fail "only $compared sets in the truth window ($(grep -m1 '^VM: truth window' <<< "$c")): the guest was too slow for the run's plan"
# Missed edges and emulated jitter no longer cost accuracy: across a gap the gyro path is trusted
# by nothing and the prediction carries the output (flagged), so the whole window is held near the
# predicted sets' own accuracy (3x + 5": the cuts at a condition-(4) failure still give a second
# of gyro output, and calibration is still converging in this short window), whatever the load. The predicted sets are
# held to 10": the simulated ground mounting (Lambda) is 20" off per axis and about 25 pairs have
# been seen by 30 s, which measure it to 20"/sqrt(25) = 4" (1 sigma) about tracker 1's boresight.
# A wrong time mapping or frame layout gives hundreds. The rate is held near the floor the rate
# sensors' noise model sets for the samples this run lost (each missed edge loses its sample, as a
# converter's would; SimGyroSource): one sample's noise (3475"/s), almost all of it cancelled by its
# neighbours, stays uncancelled when the sample is lost, so a 1 s mean of the 350 samples, 17.7"/s
# per axis with none lost, is off by sqrt(17.7^2 + f 3475^2 / (350 (1 - f)^2)) with a fraction f
# lost (25.5 / 46.8 / 66.9"/s at 1 / 5 / 10 %, the model's own Monte Carlo). The bound is 1.5x that
# as a norm over the three axes (x sqrt 3), plus 10"/s: measured 1.25x in a quiet amd64 run (0.6 %
# lost; the filter's switch is tuned for 700 Hz), 0.91x and 0.96x under stress-ng --cpu 2 (amd64
# 7.9 %, PREEMPT_RT arm64 9.8 % lost). A swapped or negated axis gives the orbital rate's size,
# 300-500"/s; before lost samples were counted in the filters, 10 % lost gave 166-185"/s.
missed=$(counter missed_edges)
rate_bound=$(awk -v m="$missed" -v e="$edges" 'BEGIN { f = m / (m + e); print 1.5 * sqrt(3) * sqrt(17.7^2 + f * 3475^2 / (350 * (1 - f)^2)) + 10 }')
echo "rate bound ${rate_bound}\"/s for $missed missed edges of $((missed + edges))"
awk -v x="$ax" -v y="$ay" -v z="$az" -v r="$rate" -v rb="$rate_bound" -v n="$np" -v a="$px" -v b="$py" -v c="$pz" \
  'BEGIN { exit !(n >= 60 && a <= 10 && b <= 10 && c <= 10 && x <= 3 * a + 5 && y <= 3 * b + 5 && z <= 3 * c + 5 && r <= rb) }' ||
  fail "output too far from the truth: $tl"
echo "gpio_trigger_test: $edges of $made edges at $gyro_hz Hz taken, trigger loss reported and cleared, $valid valid output sets and $hk_valid housekeeping sets on vcan0, $samples tracker results over CAN, attitude RMS $ax/$ay/$az arcsec against truth"
