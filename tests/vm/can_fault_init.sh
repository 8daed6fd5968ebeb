#!/bin/busybox sh
# Guest /init for tests/vm/can_fault_test.sh: orientd on vcan0 while the controller's error
# frames report error-passive, bus-off and a restart, then while vcan0 is deleted and created
# again (a CAN adapter unplugged and plugged back).
. /lib/can_guest.sh
O=/usr/bin/orientd
candump -L vcan0 > /tmp/before.log 2> /dev/null &
dump=$!
$O run --config /etc/orientd/vm.toml --duration 24 --no-frames --quiet > /tmp/run.log 2> /tmp/run.err &
daemon=$!
for i in $(seq 150); do $O status --socket /tmp/orientd.sock > /dev/null 2>&1 && break; sleep 0.1; done
sleep 2
bus() { echo "VM: can_bus $1: $($O status --socket /tmp/orientd.sock --json | grep -o '"can_bus": {[^}]*}')"; }
bus "at first"
# Error frames as a controller driver writes them (linux/can/error.h): CAN_ERR_CRTL with
# data[1] = RX/TX passive; CAN_ERR_BUSOFF; CAN_ERR_RESTARTED.
cansend vcan0 20000004#0030000000000000; sleep 1.5; bus "after error-passive"
cansend vcan0 20000040#0000000000000000; sleep 1.5; bus "after bus-off"
cansend vcan0 20000100#0000000000000000; sleep 1.5; bus "after restart"
echo "VM: replacing vcan0 (delete, add, up)"
ip link delete vcan0
sleep 1
ip link add dev vcan0 type vcan && ip link set up vcan0
candump -L vcan0 > /tmp/after.log 2> /dev/null &
dump2=$!
sleep 6
echo "VM: status after the new vcan0: $($O status --socket /tmp/orientd.sock | head -1)"
wait $daemon
echo "VM: orientd exit $?"
kill $dump $dump2 2> /dev/null
grep -E "^# orientd final|output_cycles|can_write_errors|can_queue_full|can_rx_errors|can_error|can_bus_off|can_reopen|hk_sets_sent|hk_send_failures" /tmp/run.log | sed 's/^/VM: /'
grep -E "CAN .*controller|re-opened" /tmp/run.err | head -12 | sed 's/^/VM: stderr: /'
echo "VM: re-open attempts that failed while vcan0 was away: $(grep -c 're-open failed' /tmp/run.err)"
# The housekeeping set's Health byte (0x1B0, data byte 1) as it changed on the bus.
echo "VM: health before: $(grep ' 1B0#' /tmp/before.log | cut -d'#' -f2 | cut -c3-4 | uniq | tr '\n' ' ')"
echo "VM: health after: $(grep ' 1B0#' /tmp/after.log | cut -d'#' -f2 | cut -c3-4 | uniq | tr '\n' ' ')"
$O can-decode /tmp/after.log | head -1 | sed 's/^/VM: after: /'
echo "VM-TEST-END"
poweroff -f
