#!/bin/sh
# Runs inside the guest as orientd-vmtest.service, after orientd.service: READY=1, frames on
# vcan0, status, a hang (SIGSTOP) caught by the watchdog and restarted with the calibration
# restored, and how long `systemctl stop` takes. Reports on the serial console, then powers off.
# The serial console: ttyS0 on the amd64 PC, ttyAMA0 (PL011) on the arm64 virt board.
tty=/dev/ttyS0; [ -e /dev/ttyAMA0 ] && tty=/dev/ttyAMA0
log() { echo "VMS: $*" > "$tty"; }
log "kernel $(uname -r) ($(uname -v))"
for i in $(seq 180); do systemctl is-active -q orientd && break; sleep 1; done
log "orientd $(systemctl is-active orientd) after ${i} s (Type=notify: active = READY=1 received)"
log "STATUS=$(systemctl show orientd -p StatusText --value)"
systemctl is-active -q orientd || journalctl -b -u orientd --no-pager 2>/dev/null | tail -25 | while read -r l; do log "journal: $l"; done
timeout 3 candump -L vcan0 > /tmp/c1.log
log "frames on vcan0 in 3 s: $(wc -l < /tmp/c1.log)"
log "$(orientd can-decode /tmp/c1.log)"
log "status: $(orientd status | head -1)"
sleep 8
pid1=$(systemctl show orientd -p MainPID --value)
n1=$(systemctl show orientd -p NRestarts --value)
log "state file: $(head -1 /var/lib/orientd/calibration.state 2>/dev/null)"
kill -STOP "$pid1"
log "hung pid $pid1 with SIGSTOP at $(date +%s)"
for i in $(seq 90); do n2=$(systemctl show orientd -p NRestarts --value); [ "$n2" != "$n1" ] && break; sleep 1; done
for i in $(seq 120); do systemctl is-active -q orientd && break; sleep 1; done
pid2=$(systemctl show orientd -p MainPID --value)
log "restarts $n1 -> $n2, pid $pid1 -> $pid2, now $(systemctl is-active orientd) at $(date +%s)"
journalctl -b -u orientd --no-pager 2>/dev/null | grep -E "Watchdog timeout|calibration restored|no saved calibration" | tail -3 |
  while read -r l; do log "journal: $l"; done
timeout 3 candump -L vcan0 > /tmp/c2.log
log "frames on vcan0 in 3 s after the restart: $(wc -l < /tmp/c2.log)"
t0=$(date +%s%N)
u0=$(awk '{print $1}' /proc/uptime)
systemctl stop orientd
t1=$(date +%s%N)
log "systemctl stop took $(( (t1 - t0) / 1000000 )) ms; result $(systemctl show orientd -p Result --value), exit status $(systemctl show orientd -p ExecMainStatus --value)"
# The service's own stop time, from the request to systemd's "Deactivated", both on the guest's
# monotonic clock: `systemctl stop` returning adds the client's D-Bus round trips, which took
# about 1 s of TCG time on their own in one run (the service was gone 1.07 s before it returned).
stopped=$(journalctl -b -u orientd -o short-monotonic --no-pager 2>/dev/null | grep "Deactivated successfully" | tail -1 | sed -nE 's/^\[ *([0-9.]+)\].*/\1/p')
log "service stopped $(awk -v a="$u0" -v b="$stopped" 'BEGIN { if (b == "") print "?"; else printf "%d", (b - a) * 1000 }') ms after the stop request"
journalctl -b -u orientd -o short-monotonic --no-pager 2>/dev/null | tail -4 | while read -r l; do log "journal: $l"; done
log "VMS-END"
systemctl poweroff --force
