#!/bin/busybox sh
# Guest /init for tests/vm/gpio_trigger_test.sh: a gpio-sim chip whose line 0 is the sample-clock
# trigger, orientd woken by its edges (io.trigger = "gpio") and sending on vcan0, the trackers and
# time sync fed on vcan0, a stimulus at the config's gyro.nominal_rate_hz below the GPIO IRQ thread, a 1.5 s pause in it
# (trigger lost), then edges again; hostile tracker frames and a select-mode command on the way.
/bin/busybox --install -s /bin
mount -t proc none /proc
mount -t sysfs none /sys
mount -t devtmpfs none /dev
mount -t tmpfs none /tmp
for m in can can-dev can-raw vcan configfs gpio-sim; do insmod /mods/$m.ko 2>/dev/null || echo "VM: insmod $m failed"; done
ip link add dev vcan0 type vcan && ip link set up vcan0
mount -t configfs none /sys/kernel/config
g=/sys/kernel/config/gpio-sim/orientd
mkdir $g $g/bank0 $g/bank0/line0
echo 4 > $g/bank0/num_lines
echo sample-clock > $g/bank0/line0/name
echo 1 > $g/live
chip=$(cat $g/bank0/chip_name); dev=$(cat $g/dev_name)
pull=/sys/devices/platform/$dev/$chip/sim_gpio0/pull
echo "VM: kernel $(uname -r); gpio-sim chip /dev/$chip ($dev), line 0 $(cat $g/bank0/line0/name), pull $(cat $pull)"
sed -i "s|^chip = .*|chip = \"/dev/$chip\"|" /etc/orientd/vm.toml
rate=$(sed -n 's/^nominal_rate_hz = \([0-9]*\).*/\1/p' /etc/orientd/vm.toml)
# Under emulation the guest's one CPU is at times saturated by the edge path, and a status
# answer can take longer than the client's 2 s: each status line is asked up to 5 times.
st() {
  for i in 1 2 3 4 5; do
    a=$(/usr/bin/orientd status --socket /tmp/orientd.sock 2>/dev/null) && [ -n "$a" ] && { echo "$a"; return 0; }
  done
  echo "(no status answer)"
}
uptime_s() { cut -d' ' -f1 /proc/uptime; }
# Sleeps until the guest's clock reaches $1 + $2 s, however long the work in between took.
sleep_until() { while awk -v a="$1" -v d="$2" -v n="$(uptime_s)" 'BEGIN { exit !(n < a + d) }'; do sleep 0.1; done; }
# The select-mode commands are made now, on an idle guest: an orientd process start under
# emulation takes seconds while the edges run, and must not stretch the mode period below.
mode1=$(/usr/bin/orientd can-command mode 1 --counter 1); mode0=$(/usr/bin/orientd can-command mode 0 --counter 2)
# A 4 MiB receive buffer: on the PREEMPT_RT guest the capture, a SCHED_OTHER task on the one
# CPU the real-time threads share, was once starved long enough to lose part of a set.
candump -L -r 4194304 vcan0 > /tmp/capture.log &
dump=$!
# The run outlasts the stimulus however slow the guest is; SIGTERM ends it after the last edge.
/usr/bin/orientd run --config /etc/orientd/vm.toml --duration 110 --no-frames --quiet --record /tmp/rec > /tmp/run.log 2> /tmp/run.err &
daemon=$!
for i in $(seq 600); do /usr/bin/orientd status --socket /tmp/orientd.sock > /dev/null 2>&1 && break; sleep 0.1; done
t_daemon=$(uptime_s)  # the output timeline starts as the status socket opens: the first set's time, within 0.2 s
echo "VM: daemon up; status before any edge: $(st | head -1)"
# The flight computer 1000 s ahead of CLOCK_MONOTONIC; both trackers from the daemon's own simulated world.
/usr/bin/orientd feed-trackers --config /etc/orientd/vm.toml --socket /tmp/orientd.sock --interface vcan0 \
  --fc-offset 1000 > /tmp/feed.log 2>&1 &
feed=$!
# The edges start once the feed is sending (it first builds the simulated world, seconds under
# emulation), so the calibration window below has both trackers and rate samples.
for i in $(seq 600); do st | grep -q "trackers   mode .*last result" && break; sleep 0.1; done
echo "VM: feed sending: $(st | grep 'trackers   mode')"
# The line's IRQ thread is named after the consumer ("irq/N-orientd").
for t in /proc/[0-9]*; do
  case "$(cat $t/comm 2>/dev/null)" in irq/*orientd*) echo "VM: GPIO IRQ thread $(cat $t/comm): $(chrt -p ${t#/proc/} | tr '\n' ' ')";; esac
done
# The stimulus runs SCHED_FIFO 10: below the IRQ thread (FIFO 50), so it never delays an edge's delivery.
t_edges=$(uptime_s)
chrt -f 10 /usr/bin/gpio_stimulus $pull $rate 5 | sed 's/^/VM: phase 1: /'
sleep 1.5
echo "VM: paused: $(st | head -1)"
chrt -f 10 /usr/bin/gpio_stimulus $pull $rate 40 > /tmp/phase2.log &
stim=$!
sleep 1.5
echo "VM: edges back: $(st | head -1)"
# Hostile tracker frames: a whole set with a bad CRC and a short frame (tracker 1), a short frame
# and half a set (tracker 2).
cansend vcan0 1A0#EE00000000000000; cansend vcan0 1A1#EE00000000000000; cansend vcan0 1A2#EE00000000000000
cansend vcan0 1A3#EE01140100000000; cansend vcan0 1A1#00
cansend vcan0 1A5#0102; cansend vcan0 1A4#7700000000000000; cansend vcan0 1A5#7700000000000000
echo "VM: hostile tracker frames sent"
# Select mode 1 (tracker 1 only) for 4 s by the guest's clock, then both again. A status answer
# can take seconds under emulation, so the one asked during the period does not time it.
cansend vcan0 "$mode1"
t_mode1=$(uptime_s)
sleep 1
mode_line=$(st | grep 'trackers   mode')
sleep_until "$t_mode1" 4
cansend vcan0 "$mode0"
t_mode0=$(uptime_s)
echo "VM: mode 1: $mode_line"
echo "VM: mode 1 for $(awk -v a="$t_mode1" -v b="$t_mode0" 'BEGIN { printf "%.1f", b - a }') s"
echo "VM: time sync: $(st | grep 'time sync')"
wait $stim
t_end=$(uptime_s)
sed 's/^/VM: phase 2: /' /tmp/phase2.log
# A clean stop 2 s after the last edge (exit 0), so every edge made reached a running daemon.
sleep 2
kill -TERM $daemon
wait $daemon
echo "VM: orientd exit $?"
kill -TERM $feed
wait $feed
sleep 0.5
kill $dump
grep -E "^# orientd final|gyro_edges|trigger_gaps|missed_edges|trigger_timeouts|trigger_errors|gyro_read_failures|gyro_ring_drops|output_cycles|missed_ticks|can_queue_full|can_write_errors|tracker_|time_syncs|time_sync_untimed|hk_|commands_|gyro_gaps|gyro_missing|pairs_|epochs_|cond[46]_fail|window_|outputs" /tmp/run.log | sed 's/^/VM: /'
sed 's/^/VM: stderr: /' /tmp/run.err | head -5
sed 's/^/VM: feed: /' /tmp/feed.log
# Against truth: from 25 s after the first edge (the in-flight calibration of the rate sensors'
# offset and scale converges in about that), and not before 3 s after both trackers were selected
# again (the outputs of the select period are "single"; a slow guest moves the window, it does not
# fill it with them), to 1 s before the last edge, in seconds from the first set.
skip=$(awk -v a="$t_daemon" -v b="$t_edges" -v m="$t_mode0" 'BEGIN { s = b + 25; if (m + 3 > s) s = m + 3; printf "%.1f", s - a }')
until=$(awk -v a="$t_daemon" -v e="$t_end" 'BEGIN { printf "%.1f", e - a - 1 }')
echo "VM: truth window: $skip to $until s"
/usr/bin/orientd can-decode /tmp/capture.log --housekeeping-id 0x1B0 --truth /tmp/rec/truth.csv --fc-offset 1000 --skip $skip --until $until --dbc /etc/orientd/orientd.dbc --print | sed 's/^/VM: /'
echo "VM-TEST-END"
poweroff -f
