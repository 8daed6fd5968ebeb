#!/bin/busybox sh
# Guest /init for tests/vm/gpio_trigger_test.sh: a gpio-sim chip whose line 0 is the data-ready
# trigger, orientd woken by its edges (io.trigger = "gpio") and sending on vcan0, the trackers and
# time sync fed on vcan0, a 700 Hz stimulus below the GPIO IRQ thread, a 1.5 s pause in it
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
echo data-ready > $g/bank0/line0/name
echo 1 > $g/live
chip=$(cat $g/bank0/chip_name); dev=$(cat $g/dev_name)
pull=/sys/devices/platform/$dev/$chip/sim_gpio0/pull
echo "VM: kernel $(uname -r); gpio-sim chip /dev/$chip ($dev), line 0 $(cat $g/bank0/line0/name), pull $(cat $pull)"
sed -i "s|^chip = .*|chip = \"/dev/$chip\"|" /etc/orientd/vm.toml
candump -L vcan0 > /tmp/capture.log &
dump=$!
/usr/bin/orientd run --config /etc/orientd/vm.toml --duration 46 --no-frames --quiet --record /tmp/rec > /tmp/run.log 2> /tmp/run.err &
daemon=$!
for i in $(seq 100); do /usr/bin/orientd status --socket /tmp/orientd.sock > /dev/null 2>&1 && break; sleep 0.1; done
echo "VM: daemon up; status before any edge: $(/usr/bin/orientd status --socket /tmp/orientd.sock | head -1)"
# The flight computer 1000 s ahead of CLOCK_MONOTONIC; both trackers from the daemon's own simulated world.
/usr/bin/orientd feed-trackers --config /etc/orientd/vm.toml --socket /tmp/orientd.sock --interface vcan0 \
  --fc-offset 1000 > /tmp/feed.log 2>&1 &
feed=$!
# The line's IRQ thread is named after the consumer ("irq/N-orientd").
for t in /proc/[0-9]*; do
  case "$(cat $t/comm 2>/dev/null)" in irq/*orientd*) echo "VM: GPIO IRQ thread $(cat $t/comm): $(chrt -p ${t#/proc/} | tr '\n' ' ')";; esac
done
# The stimulus runs SCHED_FIFO 10: below the IRQ thread (FIFO 50), so it never delays an edge's delivery.
chrt -f 10 /usr/bin/gpio_stimulus $pull 700 5 | sed 's/^/VM: phase 1: /'
sleep 1.5
echo "VM: paused: $(/usr/bin/orientd status --socket /tmp/orientd.sock | head -1)"
chrt -f 10 /usr/bin/gpio_stimulus $pull 700 36 > /tmp/phase2.log &
stim=$!
sleep 1.5
echo "VM: edges back: $(/usr/bin/orientd status --socket /tmp/orientd.sock | head -1)"
# Hostile tracker frames: a whole set with a bad CRC and a short frame (tracker 1), a short frame
# and half a set (tracker 2).
cansend vcan0 1A0#EE00000000000000; cansend vcan0 1A1#EE00000000000000; cansend vcan0 1A2#EE00000000000000
cansend vcan0 1A3#EE01140100000000; cansend vcan0 1A1#00
cansend vcan0 1A5#0102; cansend vcan0 1A4#7700000000000000; cansend vcan0 1A5#7700000000000000
echo "VM: hostile tracker frames sent"
# Select mode 1 (tracker 1 only) for 4 s, then both again.
cansend vcan0 $(/usr/bin/orientd can-command mode 1 --counter 1)
sleep 4
echo "VM: mode 1: $(/usr/bin/orientd status --socket /tmp/orientd.sock | grep 'trackers   mode')"
echo "VM: time sync: $(/usr/bin/orientd status --socket /tmp/orientd.sock | grep 'time sync')"
cansend vcan0 $(/usr/bin/orientd can-command mode 0 --counter 2)
wait $stim
sed 's/^/VM: phase 2: /' /tmp/phase2.log
wait $daemon
echo "VM: orientd exit $?"
wait $feed
sleep 0.5
kill $dump
grep -E "^# orientd final|gyro_edges|trigger_gaps|missed_edges|trigger_timeouts|trigger_errors|gyro_read_failures|gyro_ring_drops|output_cycles|missed_ticks|can_queue_full|can_write_errors|tracker_|time_syncs|time_sync_untimed|hk_|commands_" /tmp/run.log | sed 's/^/VM: /'
sed 's/^/VM: stderr: /' /tmp/run.err | head -5
sed 's/^/VM: feed: /' /tmp/feed.log
/usr/bin/orientd can-decode /tmp/capture.log --housekeeping-id 0x1B0 --truth /tmp/rec/truth.csv --fc-offset 1000 --skip 30 --until 42 --dbc /etc/orientd/orientd.dbc --print | sed 's/^/VM: /'
echo "VM-TEST-END"
poweroff -f
