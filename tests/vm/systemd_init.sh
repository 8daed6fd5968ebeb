#!/bin/busybox sh
# Initramfs /init for tests/vm/systemd_test.sh: load the modules (virtio and 9p, in /mods/order),
# mount the host's prepared Debian root over 9p and hand over to systemd as PID 1.
/bin/busybox --install -s /bin
mount -t proc none /proc
mount -t sysfs none /sys
mount -t devtmpfs none /dev
for m in $(cat /mods/order); do insmod /mods/$m 2>/dev/null; done
mkdir -p /newroot
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=loose host0 /newroot || { echo "VMS: cannot mount the root"; poweroff -f; }
umount /proc /sys
mount --move /dev /newroot/dev 2>/dev/null || true
exec switch_root /newroot /sbin/init
