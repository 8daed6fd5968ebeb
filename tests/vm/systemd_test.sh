#!/usr/bin/env bash
# The .deb under systemd as PID 1: a Debian 12 root (debootstrap, cached) of the package's
# architecture, the package installed with dpkg in it, Debian's kernel under QEMU with that root
# over 9p. Checks: the service becomes active through READY=1 and sends on vcan0; a hang
# (SIGSTOP) is caught by the watchdog and the service restarts with its calibration restored;
# `systemctl stop` stops it cleanly, well inside the unit's TimeoutStopSec (the 1 s stop rule
# itself is timed natively by live_cli_test.sh).
#   tests/vm/systemd_test.sh DEB WORKDIR SOURCEDIR
# An amd64 package boots qemu-system-x86_64 with Debian's amd64 kernel; an arm64 package
# qemu-system-aarch64 -M virt (a Cortex-A72) with Debian's arm64 kernel. VM_KERNEL_FLAVOUR picks
# the kernel image's flavour (default the architecture's own; rt-amd64, rt-arm64: PREEMPT_RT).
# This machine cannot run arm64 programs in a chroot (no binfmt), so for arm64 what a chroot does
# for amd64 (debootstrap's second stage, once, into the cache; installing the package) runs under
# proot with qemu-aarch64 (user-mode emulation).
set -euo pipefail
deb=$(realpath "$1"); work=$2; src=$(realpath "$3")
mkdir -p "$work"; work=$(realpath "$work")
fail() { echo "FAIL: $*" >&2; exit 1; }
. "$src/scripts/vm/lib.sh"
vm_arch "$(dpkg-deb -f "$deb" Architecture)" || fail "a package for an architecture other than amd64 or arm64"
arch=$vm_arch
mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
mirror=${mirror:-http://deb.debian.org/debian}
include=systemd,systemd-sysv,udev,kmod,iproute2,can-utils,dbus,libstdc++6,libtomlplusplus3,libgpiod2,libsystemd0
# The kernel (downloaded, not installed), for the boot and for its modules inside the root; the
# initramfs's busybox, the guest architecture's.
vm_kernel "$work" "${VM_KERNEL_FLAVOUR:-$arch}" || fail "the kernel"
kver=$vm_kver kpkg=$vm_kpkg
vm_tools "$work" || fail "the guest's tools"
busybox=$vm_tools/bin/busybox
# Kernel modules by name, with what they depend on first (the load order), from the kernel's
# modules.dep; a name that is built in (or absent) gives nothing.
mod_closure() {
  [ -f "$kpkg/lib/modules/$kver/modules.dep" ] || depmod -b "$kpkg" "$kver"
  local m line deps d seen=" "
  for m in "$@"; do
    line=$(grep -E "(^|/)$m\.ko(\.xz)?:" "$kpkg/lib/modules/$kver/modules.dep" || true)
    [ -n "$line" ] || continue
    deps=$(tr ' ' '\n' <<< "${line#*:}" | tac | tr '\n' ' ')  # modules.dep lists them last-loaded first
    for d in $deps "${line%%:*}"; do
      case "$seen" in *" $d "*) ;; *) seen="$seen$d "; echo "$d" ;; esac
    done
  done
}
make_initramfs() {  # tests/vm/systemd_init.sh as /init, with virtio and 9p
  local ird=$work/initramfs f
  rm -rf "$ird"; mkdir -p "$ird"/{bin,mods,proc,sys,dev,newroot}
  cp "$busybox" "$ird/bin/busybox"
  for f in $(mod_closure virtio_mmio virtio_pci 9pnet_virtio 9p); do
    cp "$kpkg/lib/modules/$kver/$f" "$ird/mods/"
    basename "$f" >> "$ird/mods/order"
  done
  install -m 755 "$src/tests/vm/systemd_init.sh" "$ird/init"
  (cd "$ird" && find . | cpio -o -H newc 2>/dev/null | gzip -1 > "$work/initramfs.cpio.gz")
}
boot() {  # ROOT CONSOLE_LOG TIMEOUT_S [KERNEL_ARGS [QEMU_ARGS...]]: one CPU under TCG, ROOT over 9p
  local root_dir=$1 log=$2 limit=$3 kargs=${4:-}
  shift 4 2>/dev/null || shift $#
  local q=("$@")
  [ -z "$root_dir" ] || q+=(-virtfs "local,path=$root_dir,mount_tag=host0,security_model=none,multidevs=remap")
  vm_qemu "$limit" 1024 "$work/initramfs.cpio.gz" "systemd.show_status=0 $kargs" "${q[@]}" > "$log" 2>&1 || true
}
make_initramfs
console_lines() { tr -d '\r' < "$1" | grep -ao 'VMS: .*' || true; }  # escapes before the text dropped
# A foreign (arm64) root's programs run here under proot, which runs them with qemu-aarch64
# (user-mode emulation: this machine has no binfmt) and maps the root's paths, in a mount
# namespace of its own: what they mount in the root (debootstrap's /proc and /sys) goes with it.
in_foreign_root() {  # ROOT COMMAND...
  local r=$1; shift
  unshare --mount --propagation private proot -0 -q qemu-aarch64 -r "$r" -w / "$@"
}
run_in_root() {  # ROOT LOG: the root's /vm-setup.sh, by chroot (amd64) or proot (arm64)
  if [ "$arch" = amd64 ]; then
    chroot "$1" /bin/sh /vm-setup.sh > "$2" 2>&1
  else
    in_foreign_root "$1" /bin/sh /vm-setup.sh > "$2" 2>&1
  fi
}
cache=$src/build/vm/rootfs-bookworm-$arch
if [ ! -f "$cache/.vm-root-complete" ]; then
  foreign=()
  [ "$arch" = amd64 ] || foreign=(--foreign "--arch=$arch")
  # debootstrap fetches from the network mirror, and a fetch can fail for a moment (stop 34's CI
  # run failed here once; the same command passed here in 47 s after): vm_retry tries three
  # times, each from an empty root, and the log's tail is printed when all three failed.
  debootstrap_once() {
    rm -rf "$cache"
    debootstrap "${foreign[@]}" --variant=minbase "--include=$include" bookworm "$cache" "$mirror" \
      > "$work/debootstrap.log" 2>&1 || { grep -E '^(E|W):' "$work/debootstrap.log" | tail -n 3 >&2; return 1; }
  }
  vm_retry debootstrap_once || { tail -n 20 "$work/debootstrap.log" >&2; fail "debootstrap, three tries (log: $work/debootstrap.log)"; }
  if [ "$arch" != amd64 ]; then
    # The second stage under proot, dpkg without an fsync per file (force-unsafe-io: the root is
    # a cache, rebuilt from scratch if this is cut off). Under system emulation (a TCG guest
    # running it) it had not finished after 50 min; under proot it took 406 s here.
    # proot 5.1 aborts when systemd's postinst runs systemd-sysusers ("compare_paths2: Assertion
    # `length2 > 0'", as it writes /etc/passwd: systemd links its temporary files in by an empty
    # path), so a stand-in in /usr/sbin, first on debootstrap's PATH, takes its place during it;
    # systemd-tmpfiles, which writes files the same way, gets one too. Then this machine's own systemd-sysusers
    # (the same systemd release, reading the root's sysusers.d) makes the root's system users;
    # the guest's boot runs systemd-tmpfiles itself (systemd-tmpfiles-setup.service).
    mkdir -p "$cache/etc/dpkg/dpkg.cfg.d" "$cache/usr/sbin"
    echo force-unsafe-io > "$cache/etc/dpkg/dpkg.cfg.d/vm-unsafe-io"
    for t in systemd-sysusers systemd-tmpfiles; do
      printf '#!/bin/sh\n# systemd_test.sh: a stand-in during the second stage under proot\nexit 0\n' > "$cache/usr/sbin/$t"
      chmod 755 "$cache/usr/sbin/$t"
    done
    t0=$SECONDS
    DEBOOTSTRAP_DIR=/debootstrap in_foreign_root "$cache" /debootstrap/debootstrap --second-stage \
      > "$work/second-stage.log" 2>&1 || fail "debootstrap's second stage under proot (log: $work/second-stage.log, $cache/debootstrap/debootstrap.log)"
    rm -f "$cache/usr/sbin/systemd-sysusers" "$cache/usr/sbin/systemd-tmpfiles"
    systemd-sysusers --root="$cache" > "$work/sysusers.log" 2>&1 || fail "systemd-sysusers --root (log: $work/sysusers.log)"
    echo "systemd_test: $arch root's second stage under proot in $((SECONDS - t0)) s (cached in $cache)"
  fi
  touch "$cache/.vm-root-complete"
fi
root=$work/rootfs
rm -rf "$root"
cp -a "$cache" "$root"
rm -f "$root/.vm-root-complete"
# The kernel's modules inside the root, for systemd's modprobe (depmod reads any architecture's).
mkdir -p "$root/lib/modules/$kver"
cp -a "$kpkg/lib/modules/$kver/." "$root/lib/modules/$kver/"
depmod -b "$root" "$kver"
# Test configuration: output on vcan0, one CPU, calibration saved every 2 s, a 240 s simulated run
# (the simulator pre-computes the whole run at start-up: 600 s took over 90 s of guest CPU under
# TCG on a loaded host; the daemon extends systemd's start timeout while it does, but the test's
# waits are fixed).
sed -e 's/^output = "none"/output = "can"/' -e 's/^duration_s = 7200.0/duration_s = 240.0/' -e 's/^cpu = 1/cpu = 0/' -e 's/^interval_s = 10.0/interval_s = 2.0/' \
  "$src/config/orientd.toml" > "$root/tmp/orientd-test.toml"
printf '\n[can]\ninterface = "vcan0"\n' >> "$root/tmp/orientd-test.toml"
# The simulated rate sensors at 350 Hz, as in gpio_trigger_test: at 700 Hz the FIFO threads of
# this one-CPU TCG guest overran every cycle and left systemd and the supervisor (SCHED_OTHER) so
# little CPU that `systemctl stop` took 1977–2094 ms in two runs here. What this test checks is
# the service protocol, not the rate; 700 Hz latency is measured natively (docs/benchmarks.md).
printf '\n[gyro]\nnominal_rate_hz = 350.0\nmax_gap_s = %s\n' "$(awk 'BEGIN { print 1.5 / 350 }')" >> "$root/tmp/orientd-test.toml"
# The package, installed by dpkg inside the root (postinst creates the user; the root holds its
# dependencies, and the guest has no network), then the test configuration over the shipped one.
cp "$deb" "$root/tmp/orientd.deb"
cat > "$root/vm-setup.sh" <<'SETUP'
export DEBIAN_FRONTEND=noninteractive
dpkg -i /tmp/orientd.deb || { echo "VMS: dpkg -i failed"; exit 1; }
getent passwd orientd > /dev/null || { echo "VMS: no orientd user after dpkg -i"; exit 1; }
cp /tmp/orientd-test.toml /etc/orientd/orientd.toml
/usr/bin/orientd check-config /etc/orientd/orientd.toml > /dev/null || { echo "VMS: the test config does not load"; exit 1; }
echo "VMS: installed $(dpkg-query -W -f='${Package} ${Version} ${Architecture}' orientd)"
SETUP
t0=$SECONDS
run_in_root "$root" "$work/setup.log" || { cat "$work/setup.log"; fail "installing the package in the root"; }
rm -f "$root/vm-setup.sh"
echo "systemd_test: $(grep -ao 'VMS: installed.*' "$work/setup.log" | tr -d '\r' | sed 's/^VMS: //') in $((SECONDS - t0)) s"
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
boot "$root" "$work/console.log" "${VM_TIMEOUT_S:-$([ "$arch" = amd64 ] && echo 900 || echo 1800)}"
# The console's first line carries terminal escapes before the text: keep only from "VMS: " on.
c=$(console_lines "$work/console.log")
echo "$c"
grep -q "^VMS: VMS-END" <<< "$c" || fail "the guest did not finish (console: $work/console.log)"
# The kernel asked for (VM_KERNEL_FLAVOUR: the PREEMPT_RT one says PREEMPT_RT in its version).
grep -q "^VMS: kernel $kver " <<< "$c" || fail "the guest ran another kernel than $kver"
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
