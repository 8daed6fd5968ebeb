#!/usr/bin/env bash
# CAN frame injection on Debian's real kernel SocketCAN under QEMU: orientd (io.output = "can",
# can.inputs = true) sends its output sets on vcan0 while cansend and cangen play the flight
# computer and an attacker: time sync, each command (reset calibration, set Λ), and hostile
# frames (bad CRC, wrong length, stale counter, unknown IDs, a Λ half out of sequence, a flood
# at bus rate). Passes when each case lands in its own counter, the valid commands are applied,
# the time sync shows in status, and the output keeps 10 Hz with every set valid throughout.
#   tests/vm/can_input_test.sh ORIENTD WORKDIR SOURCEDIR
set -euo pipefail
. "$(dirname "$0")/can_vm_lib.sh"
can_vm_args "$@"
can_vm_config yes
can_vm_boot "$src/tests/vm/can_input_init.sh"
expect() { local v; v=$(counter "$1"); [ "$v" = "$2" ] || fail "$1 = ${v:-?}, want $2"; echo "ok: $1 = $v"; }
expect time_syncs 2
expect commands_accepted 4           # reset, Λ X/Y, Λ Z, and the Z half out of sequence
expect commands_applied 2            # reset and the Λ pair
expect commands_refused 0
expect command_sequence_errors 1
expect can_rx_bad_frames 2           # bad CRC, wrong length
expect can_rx_stale_counter 1
other=$(counter can_rx_other_ids); overflow=$(counter can_rx_overflow)
[ $((other + overflow)) -ge 2 ] || fail "unknown IDs not counted"
flood=$((other + overflow - 2))
echo "flood: $flood frames counted (received as unknown IDs $((other - 2)), dropped by the kernel's receive queue $overflow)"
[ "$flood" -ge 1000 ] || fail "the flood was not seen ($flood frames)"
grep -q '^VM: "time_sync": {"synced": true' <<< "$c" || fail "status does not show the time sync"
line=$(grep -m1 "^VM: can-decode:" <<< "$c")
valid=$(sed -E 's/.* ([0-9]+) output sets valid.*/\1/' <<< "$line")
cycles=$(counter output_cycles)
grep -q " 0 invalid or incomplete, .* 0 counter gaps" <<< "$line" || fail "output damaged during the injections: $line"
[ "$valid" = "$cycles" ] && [ "$valid" -ge 240 ] || fail "$cycles sets sent, $valid valid on vcan0 (want ≥ 240 in 25 s)"
# Before the sync the time tag is the daemon's clock (flag bit 7 clear); after it, the flight
# computer's: the syncs said 1000.0 s and 1000.5 s, so the last set is ~1000.5 s + ≤ 25 s.
first_flags=$(sed -nE 's/^VM: set: .* flags 0x([0-9A-F]{2}) .*/\1/p' <<< "$c" | head -1)
last_tj=$(sed -nE 's/^VM: set: .* t_j ([0-9.]+) flags 0x([0-9A-F]{2}) .*/\1 \2/p' <<< "$c" | tail -1)
[ $((0x$first_flags & 0x80)) = 0 ] || fail "the first set claims flight-computer time before any sync"
read -r tj flags <<< "$last_tj"
[ $((0x$flags & 0x80)) = 128 ] || fail "the last set's time tag is not flagged as flight-computer time"
awk -v t="$tj" 'BEGIN { exit !(t > 1000.5 && t < 1030) }' || fail "last time tag $tj s is not on the synced clock (1000.5 .. 1030 s)"
echo "time tag: first set on the daemon's clock, last set at $tj s on the flight computer's clock (flags 0x$flags)"
echo "can_input_test: every injection case counted, commands applied, $valid output sets valid at 10 Hz through a $flood-frame flood"
