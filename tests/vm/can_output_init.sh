#!/bin/busybox sh
# Guest /init for tests/vm/can_output_test.sh: real kernel SocketCAN (vcan0), orientd sending its
# output sets there for 12 s, candump capturing them, then the capture decoded in the guest.
. /lib/can_guest.sh
echo "VM: kernel $(uname -r), vcan0 up"
candump -L vcan0 > /tmp/capture.log &
dump=$!
sleep 1
/usr/bin/orientd run --config /etc/orientd/vm.toml --duration 12 --no-frames --quiet > /tmp/run.log 2> /tmp/run.err
echo "VM: orientd exit $?"
sleep 1
kill $dump
grep -E "^# orientd final|output_cycles|can_queue_full|can_write_errors|deadline_misses|missed_ticks|gyro_edges|missed_edges" /tmp/run.log | sed 's/^/VM: /'
sed 's/^/VM: stderr: /' /tmp/run.err | head -5
echo "VM: frames per ID: $(for id in 180 181 182 183 184 185 186; do printf '%s=%s ' $id $(grep -c " $id#" /tmp/capture.log); done)"
/usr/bin/orientd can-decode /tmp/capture.log | sed 's/^/VM: /'
echo "VM: decode exit $?"
/usr/bin/orientd can-decode /tmp/capture.log --print | tail -2 | sed 's/^/VM: /'
# Twelve whole output sets from the middle of the capture, with the housekeeping sets between
# them, as candump wrote them, for the host to keep (tests/io/vectors/output_sets_vcan0.log).
awk 'NR > 300 && !go && / vcan0 180#/ {go = 1} go && n < 84 {print; if ($3 ~ /^18[0-6]#/) n++}' /tmp/capture.log | sed 's/^/VM: capture: /'
echo "VM-TEST-END"
poweroff -f
