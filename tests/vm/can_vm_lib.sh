# Sourced by the CAN tests under QEMU (can_output, can_input, can_fault): the arguments, the
# guest's config, the boot and the console's VM lines, shared so each test says only what it
# injects and checks. Each test: `. "$(dirname "$0")/can_vm_lib.sh"; can_vm_args "$@"; ...`.

fail() { echo "FAIL: $*" >&2; exit 1; }

# ORIENTD WORKDIR SOURCEDIR, as every VM test takes them. An arm64 ORIENTD boots the arm64
# guest (scripts/vm/boot-initramfs, VM_ARCH=arm64); on this machine it runs under qemu-aarch64.
can_vm_args() {
  orientd=$1 work=$2 src=$3
  mkdir -p "$work"
  work=$(realpath "$work")
  host_orientd=("$orientd")
  case "$(file -bL "$orientd")" in
    *aarch64*) export VM_ARCH=arm64; host_orientd=(qemu-aarch64 -L / "$orientd") ;;
  esac
}

# The shipped default with io.output = "can" on vcan0, one CPU (the guest has one), the status
# socket in the guest's /tmp; `can_vm_config yes` also reads time sync and commands (can.inputs).
can_vm_config() {
  cfg=$work/vm.toml
  sed -e 's/^output = "stdout".*/output = "can"/' -e 's/^cpu = 1/cpu = 0/' -e 's|^socket = .*|socket = "/tmp/orientd.sock"|' \
    "$src/config/default.toml" > "$cfg"
  printf '\n[can]\ninterface = "vcan0"\n' >> "$cfg"
  [ "${1:-no}" = yes ] && printf 'inputs = true\n' >> "$cfg"
  "${host_orientd[@]}" check-config "$cfg" > /dev/null
}

# Boots the guest with INIT (tests/vm/*_init.sh, which sources /lib/can_guest.sh), the daemon and
# the config; leaves the console's VM lines in $c and fails unless the guest finished and orientd
# exited 0 there.
can_vm_boot() {
  "$src/scripts/vm/boot-initramfs" "$work" "$1" "$orientd:/usr/bin/orientd" "$cfg:/etc/orientd/vm.toml" \
    "$src/tests/vm/can_guest.sh:/lib/can_guest.sh" > "$work/console.log" 2>&1 || true
  c=$(tr -d '\r' < "$work/console.log" | grep -ao 'VM.*' || true)
  grep -v "^VM: capture: " <<< "$c" || true
  grep -q "^VM-TEST-END" <<< "$c" || fail "the guest did not finish (console in $work/console.log)"
  grep -q "^VM: orientd exit 0" <<< "$c" || fail "orientd did not exit 0 in the guest"
}

# A runtime counter from the daemon's final listing in the console.
counter() { sed -nE "s/^VM: #   $1 +([0-9]+).*/\1/p" <<< "$c" | head -1; }
