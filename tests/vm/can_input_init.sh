#!/bin/busybox sh
# Guest /init for tests/vm/can_input_test.sh: orientd sending on vcan0 while the flight
# computer's side (cansend, cangen) injects time sync, each command, and hostile frames.
. /lib/can_guest.sh
O=/usr/bin/orientd
candump -L vcan0,180:7F8 > /tmp/capture.log &   # the output sets only
dump=$!
$O run --config /etc/orientd/vm.toml --duration 25 --no-frames --quiet > /tmp/run.log 2> /tmp/run.err &
daemon=$!
for i in $(seq 150); do $O status --socket /tmp/orientd.sock > /dev/null 2>&1 && break; sleep 0.1; done
sleep 2
inject() { echo "VM: inject $1: cansend $2"; cansend vcan0 "$2"; sleep 0.3; }
inject "time sync 1" "$($O can-command time-sync 1000000000 --counter 1)"
inject "time sync 2" "$($O can-command time-sync 1000500000 --counter 2)"
inject "reset calibration" "$($O can-command reset-calibration --counter 1)"
set -- $($O can-command lambda 10 -20 3 --counter 2)
inject "set lambda X/Y" "$1"
inject "set lambda Z+apply" "$2"
good=$($O can-command reset-calibration --counter 10)
last=${good#"${good%??}"}
inject "bad CRC" "${good%??}$(printf '%02X' $(( (0x$last + 1) & 255 )))"
inject "wrong length" "190#0A01000000"
inject "stale counter (replay of reset 1)" "$($O can-command reset-calibration --counter 1)"
inject "unknown ID" "123#1122334455667788"
inject "unknown extended ID" "12345678#00"
set -- $($O can-command lambda 1 1 1 --counter 20)
inject "lambda Z without X/Y" "$2"
echo "VM: status: $($O status --socket /tmp/orientd.sock | grep -E 'time sync|orientd:')"
$O status --socket /tmp/orientd.sock --json | grep -o '"time_sync": {[^}]*}' | sed 's/^/VM: /'
echo "VM: flood: cangen 20000 frames at bus rate on ID 0x200"
cangen vcan0 -g 0 -I 200 -L 8 -n 20000 2>&1 | tail -1 | sed 's/^/VM: cangen: /'
sleep 1
echo "VM: after the flood: $($O status --socket /tmp/orientd.sock | head -1)"
wait $daemon
echo "VM: orientd exit $?"
sleep 0.5
kill $dump
grep -E "^# orientd final|output_cycles|missed_ticks|can_rx|commands_|command_sequence|time_syncs|control_ring|can_error|can_bus_off|can_queue_full|can_write_errors" /tmp/run.log | sed 's/^/VM: /'
sed 's/^/VM: stderr: /' /tmp/run.err | grep -v "sent .* ms late" | head -5
$O can-decode /tmp/capture.log | sed 's/^/VM: /'
$O can-decode /tmp/capture.log --print | grep '^set ' | sed -n '1p;$p' | sed 's/^/VM: set: /'
echo "VM-TEST-END"
poweroff -f
