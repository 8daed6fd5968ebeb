#!/bin/busybox sh
# Initramfs /init for tests/vm/systemd_test.sh: load virtio and 9p, mount the host's prepared
# Debian root over 9p and hand over to systemd as PID 1.
# With vm_setup on the kernel command line it runs the root's /vm-setup.sh in it instead and
# powers off: on a foreign architecture (arm64) the host cannot run the root's programs (no
# binfmt), so what a chroot does for amd64 (debootstrap's second stage, installing the package)
# runs here, in the guest.
/bin/busybox --install -s /bin
mount -t proc none /proc
mount -t sysfs none /sys
mount -t devtmpfs none /dev
for m in virtio_ring virtio virtio_mmio virtio_pci_legacy_dev virtio_pci_modern_dev virtio_pci netfs fscache 9pnet 9pnet_virtio 9p; do
  [ -f /mods/$m.ko ] && insmod /mods/$m.ko 2>/dev/null
done
mkdir -p /newroot
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=loose host0 /newroot || { echo "VMS: cannot mount the root"; poweroff -f; }
if grep -qw vm_setup /proc/cmdline; then
  mkdir -p /newroot/proc /newroot/sys /newroot/dev
  mount -t proc none /newroot/proc
  mount -t sysfs none /newroot/sys
  mount -o bind /dev /newroot/dev
  chroot /newroot /bin/sh /vm-setup.sh
  echo "VMS: setup exit $?"
  umount /newroot/dev /newroot/sys /newroot/proc
  sync
  umount /newroot
  poweroff -f
fi
umount /proc /sys
mount --move /dev /newroot/dev 2>/dev/null || true
exec switch_root /newroot /sbin/init
