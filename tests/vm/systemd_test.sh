#!/usr/bin/env bash
# The .deb under systemd as PID 1: a Debian 12 root (debootstrap, cached), the package installed
# with dpkg in it, Debian's kernel under QEMU with that root over 9p. Checks: the service becomes
# active through READY=1 and sends on vcan0; a hang (SIGSTOP) is caught by the watchdog and the
# service restarts with its calibration restored; `systemctl stop` stops it cleanly, well inside
# the unit's TimeoutStopSec (the 1 s stop rule itself is timed natively by live_cli_test.sh).
#   tests/vm/systemd_test.sh DEB WORKDIR SOURCEDIR
set -euo pipefail
deb=$(realpath "$1"); work=$2; src=$(realpath "$3")
mkdir -p "$work"; work=$(realpath "$work")
fail() { echo "FAIL: $*" >&2; exit 1; }
cache=$src/build/vm/rootfs-bookworm
if [ ! -x "$cache/sbin/init" ]; then
  rm -rf "$cache"
  mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  debootstrap --variant=minbase --include=systemd,systemd-sysv,udev,kmod,iproute2,can-utils,dbus,libstdc++6,libtomlplusplus3 \
    bookworm "$cache" "${mirror:-http://deb.debian.org/debian}" > "$work/debootstrap.log" 2>&1 || fail "debootstrap (log: $work/debootstrap.log)"
fi
root=$work/rootfs
rm -rf "$root"
cp -a "$cache" "$root"
# Kernel (downloaded, not installed) and its CAN modules inside the root, for systemd's modprobe.
kver=$(apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-[0-9]/ { sub("linux-image-", "", $2); print $2; exit }')
kpkg=$work/kernel-$kver/pkg
if [ ! -d "$kpkg" ]; then
  mkdir -p "$work/kernel-$kver" && (cd "$work/kernel-$kver" && apt-get download -qq "linux-image-$kver" 2>/dev/null)
  dpkg-deb -x "$work/kernel-$kver"/linux-image-"$kver"_*.deb "$kpkg"
fi
mkdir -p "$root/lib/modules/$kver"
cp -a "$kpkg/lib/modules/$kver/." "$root/lib/modules/$kver/"
chroot "$root" /sbin/depmod "$kver"
# The package, installed by dpkg inside the root (postinst creates the user).
cp "$deb" "$root/tmp/orientd.deb"
chroot "$root" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends /tmp/orientd.deb \
  > "$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log"; fail "apt install of the package in the root"; }
chroot "$root" getent passwd orientd > /dev/null || fail "no orientd user in the root after dpkg -i"
# Test configuration: output on vcan0, one CPU, calibration saved every 2 s, a 240 s simulated run
# (the simulator pre-computes the whole run at start-up: 600 s took over 90 s of guest CPU under
# TCG on a loaded host; the daemon extends systemd's start timeout while it does, but the test's
# waits are fixed).
sed -e 's/^output = "none"/output = "can"/' -e 's/^duration_s = 7200.0/duration_s = 240.0/' -e 's/^cpu = 1/cpu = 0/' -e 's/^interval_s = 10.0/interval_s = 2.0/' \
  "$src/config/orientd.toml" > "$root/etc/orientd/orientd.toml"
printf '\n[can]\ninterface = "vcan0"\n' >> "$root/etc/orientd/orientd.toml"
# The simulated rate sensors at 350 Hz, as in gpio_trigger_test: at 700 Hz the FIFO threads of
# this one-CPU TCG guest overran every cycle and left systemd and the supervisor (SCHED_OTHER) so
# little CPU that `systemctl stop` took 1977–2094 ms in two runs here. What this test checks is
# the service protocol, not the rate; 700 Hz latency is measured natively (docs/benchmarks.md).
printf '\n[gyro]\nnominal_rate_hz = 350.0\nmax_gap_s = %s\n' "$(awk 'BEGIN { print 1.5 / 350 }')" >> "$root/etc/orientd/orientd.toml"
chroot "$root" /usr/bin/orientd check-config /etc/orientd/orientd.toml > /dev/null || fail "test config"
cat > "$root/etc/systemd/system/vcan0.service" <<'UNIT'
[Unit]
Description=virtual CAN bus vcan0 for the test
Before=orientd.service
[Service]
Type=oneshot
RemainAfterExit=yes
ExecStart=/sbin/modprobe vcan
ExecStart=/sbin/ip link add dev vcan0 type vcan
ExecStart=/sbin/ip link set up vcan0
[Install]
WantedBy=multi-user.target
UNIT
mkdir -p "$root/etc/systemd/system/orientd.service.d"
printf '[Unit]\nRequires=vcan0.service\nAfter=vcan0.service\n' > "$root/etc/systemd/system/orientd.service.d/vcan.conf"
install -m 755 "$src/tests/vm/systemd_check.sh" "$root/usr/local/bin/orientd-vmcheck"
cat > "$root/etc/systemd/system/orientd-vmtest.service" <<'UNIT'
[Unit]
Description=orientd VM test
After=orientd.service
[Service]
Type=oneshot
ExecStart=/usr/local/bin/orientd-vmcheck
[Install]
WantedBy=multi-user.target
UNIT
mkdir -p "$root/etc/systemd/journald.conf.d"
printf '[Journal]\nStorage=volatile\n' > "$root/etc/systemd/journald.conf.d/volatile.conf"
echo orientd-vm > "$root/etc/hostname"
systemctl --root="$root" enable orientd.service vcan0.service orientd-vmtest.service > /dev/null 2>&1
systemctl --root="$root" mask serial-getty@ttyS0.service getty@tty1.service systemd-timesyncd.service > /dev/null 2>&1 || true
# Initramfs: busybox and the virtio/9p modules, /init mounts the root and starts systemd.
ird=$work/initramfs
rm -rf "$ird"; mkdir -p "$ird"/{bin,mods,proc,sys,dev,newroot}
cp /bin/busybox "$ird/bin/"
for m in virtio_ring virtio virtio_pci_legacy_dev virtio_pci_modern_dev virtio_pci netfs fscache 9pnet 9pnet_virtio 9p; do
  f=$(find "$kpkg/lib/modules/$kver" -name "$m.ko" | head -1)
  [ -n "$f" ] && cp "$f" "$ird/mods/"
done
install -m 755 "$src/tests/vm/systemd_init.sh" "$ird/init"
(cd "$ird" && find . | cpio -o -H newc 2>/dev/null | gzip -1 > "$work/initramfs.cpio.gz")
timeout 900 qemu-system-x86_64 -nographic -no-reboot -accel tcg,thread=single -smp 1 -cpu max -m 1024 -nic none \
  -kernel "$kpkg/boot/vmlinuz-$kver" -initrd "$work/initramfs.cpio.gz" \
  -virtfs "local,path=$root,mount_tag=host0,security_model=none,multidevs=remap" \
  -append "console=ttyS0 panic=-1 quiet systemd.show_status=0" < /dev/null > "$work/console.log" 2>&1 || true
# The console's first line carries terminal escapes before the text: keep only from "VMS: " on.
c=$(tr -d '\r' < "$work/console.log" | grep -ao 'VMS: .*' || true)
echo "$c"
grep -q "^VMS: VMS-END" <<< "$c" || fail "the guest did not finish (console: $work/console.log)"
grep -q "^VMS: orientd active after" <<< "$c" || fail "the service never became active (READY=1)"
grep -Eq "^VMS: can-decode: .* [1-9][0-9]* output sets valid, 0 invalid or incomplete" <<< "$c" || fail "no valid output sets on vcan0 (or damaged ones)"
grep -Eq "^VMS: restarts 0 -> [1-9]" <<< "$c" || fail "the watchdog did not restart the hung service"
grep -q "^VMS: journal: .*calibration restored from /var/lib/orientd/calibration.state" <<< "$c" || fail "calibration not restored after the restart"
# The limit is on the service: from the stop request to systemd's "Deactivated" (guest monotonic
# clock). `systemctl stop` returning is reported too; under TCG its own D-Bus work adds up to ~1 s.
# Under TCG the stop took 993-1937 ms over six runs here, and a CI guest ran about twice as slow
# as this one: a 2 s limit made the verdict depend on the machine. A stop that hangs meets the
# unit's TimeoutStopSec (5 s) and SIGKILL, which "result success, exit status 0" already refuses;
# the limit below catches one that takes most of that time.
ms=$(sed -nE 's/^VMS: systemctl stop took ([0-9]+) ms.*/\1/p' <<< "$c")
svc=$(sed -nE 's/^VMS: service stopped ([0-9]+) ms after the stop request.*/\1/p' <<< "$c")
grep -q "^VMS: systemctl stop took .*result success, exit status 0" <<< "$c" || fail "the stop did not end in success with exit 0"
[ -n "$svc" ] && [ "$svc" -lt 4000 ] || fail "the service took ${svc:-?} ms to stop (limit 4000 under emulation; systemctl returned after ${ms:-?} ms)"
echo "systemd_test: active via READY=1, frames on vcan0, watchdog restart with calibration restored, service stopped in $svc ms (systemctl returned after $ms ms)"
