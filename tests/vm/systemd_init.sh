#!/bin/busybox sh
# Initramfs /init for tests/vm/systemd_test.sh: load the modules (virtio, 9p, virtio_blk, ext4, in
# /mods/order), mount the host's prepared Debian root over 9p and hand over to systemd as PID 1.
# With vm_setup on the kernel command line it runs the root's /vm-setup.sh in it instead and
# powers off: on a foreign architecture (arm64) the host cannot run the root's programs (no
# binfmt), so what a chroot does for amd64 (debootstrap's second stage, installing the package)
# runs here, in the guest.
/bin/busybox --install -s /bin
mount -t proc none /proc
mount -t sysfs none /sys
mount -t devtmpfs none /dev
for m in $(cat /mods/order); do insmod /mods/$m 2>/dev/null; done
mkdir -p /newroot
if grep -qw vm_disk /proc/cmdline; then
  mount -t ext4 /dev/vda /newroot || { echo "VMS: cannot mount /dev/vda"; poweroff -f; }
else
  mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=loose host0 /newroot || { echo "VMS: cannot mount the root"; poweroff -f; }
fi
if grep -qw vm_setup /proc/cmdline; then
  mkdir -p /newroot/proc /newroot/sys /newroot/dev
  mount -t proc none /newroot/proc
  mount -t sysfs none /newroot/sys
  mount -o bind /dev /newroot/dev
  chroot /newroot /bin/sh /vm-setup.sh
  rc=$?
  echo "VMS: setup exit $rc"
  # vm_disk: the root was a disk (/dev/vda); the host gets it back as a tar archive on /dev/vdb.
  if [ $rc = 0 ] && grep -qw vm_disk /proc/cmdline; then
    chroot /newroot tar --one-file-system --numeric-owner -C / -cf /dev/vdb . && echo "VMS: root archived"
  fi
  umount /newroot/dev /newroot/sys /newroot/proc
  sync
  umount /newroot
  poweroff -f
fi
umount /proc /sys
mount --move /dev /newroot/dev 2>/dev/null || true
exec switch_root /newroot /sbin/init
