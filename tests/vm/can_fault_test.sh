#!/usr/bin/env bash
# CAN faults on Debian's real kernel SocketCAN under QEMU: the controller's error frames
# (error-passive, bus-off, restarted) must show in `orientd status` and in the housekeeping
# set's Health bits (5: error-passive or worse, 6: bus-off) and clear on the restart; an
# interface that disappears and comes back (vcan0 deleted and created again) must get its
# sockets re-opened, so that output sets and housekeeping sets flow on the new interface.
#   tests/vm/can_fault_test.sh ORIENTD WORKDIR SOURCEDIR
set -euo pipefail
. "$(dirname "$0")/can_vm_lib.sh"
can_vm_args "$@"
can_vm_config yes
can_vm_boot "$src/tests/vm/can_fault_init.sh"
state() { grep "^VM: can_bus $1:" <<< "$c" | grep -q "\"state\": \"$2\"" || fail "status $1 does not say $2: $(grep "^VM: can_bus $1:" <<< "$c")"; echo "ok: status $1: $2"; }
state "at first" error-active
state "after error-passive" error-passive
state "after bus-off" bus-off
state "after restart" error-active
[ "$(counter can_error_passive)" = 1 ] || fail "can_error_passive = $(counter can_error_passive), want 1"
[ "$(counter can_bus_off)" = 1 ] || fail "can_bus_off = $(counter can_bus_off), want 1"
# Health bits on the bus: 0x01 healthy, then 0x21 (+ error-passive), 0x61 (+ bus-off), 0x01.
health=$(sed -nE 's/^VM: health before: //p' <<< "$c")
grep -qE "^01 21 61 01" <<< "$health" || fail "the housekeeping set's Health went $health, want 01 21 61 01"
echo "ok: Health on the bus: $health"
# Each of the three sockets (inputs, output, housekeeping set) re-opened on the new vcan0, once
# or twice: `ip link add` and `ip link set up` are two steps, and a socket bound in between
# (bind succeeds on a down interface) fails its first send with ENETDOWN and is re-opened again,
# as it would be behind a USB adapter that is plugged back in. A third re-open of one socket, or
# a counter that disagrees with the lines on stderr, would be a re-open loop or a lost count.
reopens=$(counter can_reopens)
named=0
for s in "CAN inputs" "CAN output" "CAN housekeeping set"; do
  n=$(grep -c "^VM: stderr: orientd: $s: socket re-opened" <<< "$c" || true)
  [ "$n" -ge 1 ] && [ "$n" -le 2 ] || fail "$s: re-opened $n times on stderr, want 1 or 2"
  named=$((named + n))
done
[ "${reopens:-0}" = "$named" ] || fail "can_reopens = ${reopens:-?}, but stderr names $named re-opens"
after=$(grep -m1 "^VM: after: can-decode:" <<< "$c")
valid=$(sed -E 's/.* ([0-9]+) output sets valid.*/\1/' <<< "$after")
[ "${valid:-0}" -ge 40 ] || fail "only ${valid:-0} output sets on the new vcan0 in 6 s: $after"
grep -qE "^VM: health after: (.* )?01" <<< "$c" || fail "no healthy housekeeping set on the new vcan0"
echo "can_fault_test: error-passive, bus-off and restart in status and Health; after vcan0 was replaced, $reopens sockets re-opened and $valid output sets valid on the new one"
