#!/usr/bin/env bash
# orientd on Debian's real kernel SocketCAN under QEMU: the embedded default with io.output = "can"
# on vcan0 for 12 s; candump captures; `orientd can-decode` assembles and checks every output set
# (counter, CRC, layout). Passes when the sets arrive at 10 Hz, all valid, none lost.
# Emulated timing jitter is milliseconds: this checks function and counts, not latency.
#   tests/vm/can_output_test.sh ORIENTD WORKDIR SOURCEDIR
set -euo pipefail
. "$(dirname "$0")/can_vm_lib.sh"
can_vm_args "$@"
can_vm_config
can_vm_boot "$src/tests/vm/can_output_init.sh"
line=$(grep -m1 "^VM: can-decode:" "$work/console.log" | tr -d "\r")
valid=$(echo "$line" | sed -E 's/.* ([0-9]+) output sets valid.*/\1/')
invalid=$(echo "$line" | sed -E 's/.* ([0-9]+) invalid or incomplete.*/\1/')
gaps=$(echo "$line" | sed -E 's/.* ([0-9]+) counter gaps.*/\1/')
cycles=$(grep "^VM: #   output_cycles" "$work/console.log" | tr -d '\r' | awk '{print $4}')
echo "sets: $valid valid, $invalid invalid, $gaps gaps, $cycles cycles sent"
[ "$valid" -ge 110 ] || fail "only $valid valid sets in 12 s (want ≥ 110 at 10 Hz)"
[ "$invalid" = 0 ] || fail "$invalid damaged or incomplete sets"
[ "$gaps" = 0 ] || fail "$gaps counter gaps (lost sets)"
[ "$valid" = "$cycles" ] || fail "$cycles sets sent but $valid received"
grep "^VM: capture: " "$work/console.log" | sed 's/^VM: capture: //' | tr -d '\r' > "$work/capture_vcan0.log"
[ "$(grep -c ' 18[0-6]#' "$work/capture_vcan0.log")" = 84 ] || fail "the guest did not print twelve whole sets of its capture"
echo "can_output_test: $valid output sets on vcan0 at 10 Hz, every one valid; 12 of them in $work/capture_vcan0.log"
