# Sourced by the guests' /init scripts of the CAN tests: busybox, the kernel's file systems, the
# CAN modules, and vcan0 up (MTU 72, so CAN FD frames fit too).
/bin/busybox --install -s /bin
mount -t proc none /proc
mount -t sysfs none /sys
mount -t devtmpfs none /dev
mount -t tmpfs none /tmp
for m in can can-dev can-raw vcan; do insmod /mods/$m.ko || echo "VM: insmod $m failed"; done
ip link add dev vcan0 type vcan
ip link set vcan0 mtu 72
ip link set up vcan0
