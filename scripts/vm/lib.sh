# Sourced by scripts/vm/boot-initramfs and tests/vm/systemd_test.sh: the guest architecture's
# names, Debian's kernel and the guest's own tools (downloaded and unpacked, never installed on
# the host), and the QEMU command line. Debian packages only.

# vm_retry COMMAND...: COMMAND up to three times, 20 s apart, for what fetches from the network
# mirror (a fetch can fail for a moment; a CI run failed once on one). Returns its last status.
vm_retry() {
  local try
  for try in 1 2 3; do
    "$@" && return 0
    [ "$try" = 3 ] || { echo "vm: try $try of 3 failed: $*" >&2; sleep 20; }
  done
  return 1
}

# vm_arch ARCH: sets vm_arch, vm_pkg_arch (the apt suffix), vm_triplet, vm_console.
vm_arch() {
  vm_arch=$1
  case "$vm_arch" in
    amd64) vm_pkg_arch="" vm_triplet=x86_64-linux-gnu vm_console=ttyS0 ;;
    arm64) vm_pkg_arch=":arm64" vm_triplet=aarch64-linux-gnu vm_console=ttyAMA0 ;;
    *) echo "vm: architecture $vm_arch: amd64 or arm64" >&2; return 2 ;;
  esac
}

# vm_kernel WORKDIR FLAVOUR: Debian's kernel image of that flavour (amd64, arm64, rt-amd64,
# rt-arm64) for vm_arch, unpacked once under WORKDIR. Sets vm_kver, vm_kpkg (the unpacked
# package: boot/vmlinuz-KVER, lib/modules/KVER) and vm_vmlinuz.
vm_kernel() {
  local work=$1 flavour=$2 kdir
  vm_kver=$(apt-cache depends "linux-image-$flavour$vm_pkg_arch" | awk '/Depends: linux-image-[0-9]/ { sub("linux-image-", "", $2); sub(":.*", "", $2); print $2; exit }')
  [ -n "$vm_kver" ] || { echo "vm: cannot resolve the kernel version of linux-image-$flavour$vm_pkg_arch" >&2; return 1; }
  kdir=$work/kernel-$vm_kver
  vm_kpkg=$kdir/pkg
  vm_vmlinuz=$vm_kpkg/boot/vmlinuz-$vm_kver
  # The stamp is written last: an unpack cut off (a full disk did it once) is redone.
  if [ ! -f "$kdir/.unpacked" ]; then
    rm -rf "$kdir"; mkdir -p "$kdir"
    (cd "$kdir" && vm_retry apt-get download -qq "linux-image-$vm_kver$vm_pkg_arch" 2>/dev/null) ||
      { echo "vm: apt-get download linux-image-$vm_kver$vm_pkg_arch failed" >&2; return 1; }
    dpkg-deb -x "$kdir"/linux-image-"$vm_kver"_*.deb "$vm_kpkg" || { echo "vm: unpacking linux-image-$vm_kver failed" >&2; return 1; }
    touch "$kdir/.unpacked"
  fi
}

# vm_tools WORKDIR: the guest's busybox, can-utils and util-linux (chrt). This machine's own for
# amd64 (vm_tools=/); for arm64 the arm64 packages, unpacked once under WORKDIR.
vm_tools() {
  vm_tools=/
  [ "$vm_arch" != amd64 ] || return 0
  vm_tools=$1/tools-$vm_arch
  [ ! -f "$vm_tools/.unpacked" ] || return 0
  rm -rf "$vm_tools"; mkdir -p "$vm_tools/debs"
  (cd "$vm_tools/debs" && vm_retry apt-get download -qq "busybox-static$vm_pkg_arch" "can-utils$vm_pkg_arch" "util-linux$vm_pkg_arch" 2>/dev/null) ||
    { echo "vm: apt-get download of the $vm_arch busybox-static, can-utils, util-linux failed" >&2; return 1; }
  local d
  for d in "$vm_tools"/debs/*.deb; do dpkg-deb -x "$d" "$vm_tools" || { echo "vm: unpacking $d failed" >&2; return 1; }; done
  touch "$vm_tools/.unpacked"
}

# vm_qemu TIMEOUT_S MEM_MB INITRD KERNEL_ARGS [QEMU_ARGS...]: vm_vmlinuz with INITRD on one CPU
# under TCG (the host has no KVM), no network, the console on stdout; arm64 as
# qemu-system-aarch64 -M virt with a Cortex-A72. Returns timeout's status.
vm_qemu() {
  local limit=$1 mem=$2 initrd=$3 kargs=$4
  shift 4
  local q=(-nographic -no-reboot -accel tcg,thread=single -smp 1 -m "$mem" -nic none
           -kernel "$vm_vmlinuz" -initrd "$initrd" -append "console=$vm_console panic=-1 quiet $kargs" "$@")
  if [ "$vm_arch" = arm64 ]; then
    timeout "$limit" qemu-system-aarch64 -M virt -cpu cortex-a72 "${q[@]}" < /dev/null
  else
    timeout "$limit" qemu-system-x86_64 -cpu max "${q[@]}" < /dev/null
  fi
}
