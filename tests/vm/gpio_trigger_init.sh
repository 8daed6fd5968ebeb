#!/bin/busybox sh
# Guest /init for tests/vm/gpio_trigger_test.sh: a gpio-sim chip whose line 0 is the data-ready
# trigger, orientd woken by its edges (io.trigger = "gpio") and sending on vcan0, a 700 Hz
# stimulus below the GPIO IRQ thread, a 1.5 s pause in it (trigger lost), then edges again.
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
/usr/bin/orientd run --config /etc/orientd/vm.toml --duration 14 --no-frames --quiet > /tmp/run.log 2> /tmp/run.err &
daemon=$!
for i in $(seq 100); do /usr/bin/orientd status --socket /tmp/orientd.sock > /dev/null 2>&1 && break; sleep 0.1; done
echo "VM: daemon up; status before any edge: $(/usr/bin/orientd status --socket /tmp/orientd.sock | head -1)"
# The line's IRQ thread is named after the consumer ("irq/N-orientd").
for t in /proc/[0-9]*; do
  case "$(cat $t/comm 2>/dev/null)" in irq/*orientd*) echo "VM: GPIO IRQ thread $(cat $t/comm): $(chrt -p ${t#/proc/} | tr '\n' ' ')";; esac
done
# The stimulus runs SCHED_FIFO 10: below the IRQ thread (FIFO 50), so it never delays an edge's delivery.
chrt -f 10 /usr/bin/gpio_stimulus $pull 700 5 | sed 's/^/VM: phase 1: /'
sleep 1.5
echo "VM: paused: $(/usr/bin/orientd status --socket /tmp/orientd.sock | head -1)"
chrt -f 10 /usr/bin/gpio_stimulus $pull 700 3 > /tmp/phase2.log &
stim=$!
sleep 1.5
echo "VM: edges back: $(/usr/bin/orientd status --socket /tmp/orientd.sock | head -1)"
wait $stim
sed 's/^/VM: phase 2: /' /tmp/phase2.log
wait $daemon
echo "VM: orientd exit $?"
sleep 0.5
kill $dump
grep -E "^# orientd final|gyro_edges|trigger_gaps|missed_edges|trigger_timeouts|trigger_errors|gyro_read_failures|gyro_ring_drops|output_cycles|missed_ticks|can_queue_full|can_write_errors" /tmp/run.log | sed 's/^/VM: /'
sed 's/^/VM: stderr: /' /tmp/run.err | head -5
/usr/bin/orientd can-decode /tmp/capture.log | sed 's/^/VM: /'
echo "VM-TEST-END"
poweroff -f
