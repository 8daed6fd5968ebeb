#!/usr/bin/env bash
# The reference board's device-tree overlay (board/cm4/orientd-cm4.dts, docs/board-bringup.md):
#   - dtc compiles it with no warning (syntax, and every label it defines and uses itself);
#   - the labels it takes from the CM4's base tree, resolved by the firmware when it applies the
#     overlay, are exactly the ones the guide names (gpio, spi0, spi1, pwm, uart3): a typo there
#     would only fail on the board;
#   - what it declares agrees with config/hardware-example.toml: the ADC on SPI0 CE0 in SPI
#     mode 1 at no more than the part's 17 MHz and at least adc.speed_hz, the sample clock on
#     the line gpio.line, and the CAN controller as the MCP2518FD behind can0.
# Usage: board_overlay_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=${1:?source dir} work=${2:?work dir}
fail() { echo "board_overlay_test: FAIL: $*" >&2; exit 1; }
command -v dtc > /dev/null || fail "dtc not installed (device-tree-compiler; scripts/install-deps)"
mkdir -p "$work"
dts=$src/board/cm4/orientd-cm4.dts
dtbo=$work/orientd-cm4.dtbo
dtc -@ -I dts -O dtb -o "$dtbo" "$dts" 2> "$work/dtc.err" || { cat "$work/dtc.err"; fail "dtc refused the overlay"; }
[ ! -s "$work/dtc.err" ] || { cat "$work/dtc.err"; fail "dtc warned"; }

fixups=$(fdtget -p "$dtbo" /__fixups__ | sort | tr '\n' ' ')
[ "$fixups" = "gpio pwm spi0 spi1 uart3 " ] || fail "labels taken from the base tree: '$fixups' (expected gpio pwm spi0 spi1 uart3)"

adc=/fragment@1/__overlay__/adc@0
[ "$(fdtget "$dtbo" /fragment@1/__overlay__ status)" = okay ] || fail "spi0 not enabled"
[ "$(fdtget "$dtbo" $adc reg)" = 0 ] || fail "the ADC is not on chip select 0 (adc.device = /dev/spidev0.0)"
fdtget "$dtbo" $adc spi-cpha > /dev/null 2>&1 || fail "the ADC node is not SPI mode 1 (spi-cpha)"
if fdtget "$dtbo" $adc spi-cpol > /dev/null 2>&1; then fail "the ADC node sets spi-cpol (mode 3, not 1)"; fi
max_hz=$(fdtget "$dtbo" $adc spi-max-frequency)
[ "$max_hz" -le 17000000 ] || fail "spi-max-frequency $max_hz above the ADS8688's 17 MHz"

cfg=$src/config/hardware-example.toml
value() { sed -n "/^\[$1\]/,/^\[/s/^$2 *= *\([^ #]*\).*/\1/p" "$cfg" | head -1 | tr -d '"'; }
speed=$(value adc speed_hz)
[ "$speed" -le "$max_hz" ] || fail "adc.speed_hz $speed above the overlay's spi-max-frequency $max_hz"
[ "$(value adc device)" = /dev/spidev0.0 ] || fail "adc.device is not SPI0 CE0"
line=$(value gpio line)
[ "$(fdtget "$dtbo" /fragment@0/__overlay__/orientd_sample_clock_pins brcm,pins)" = "$line" ] ||
  fail "the overlay's sample-clock pin is not gpio.line = $line"
[ "$(fdtget "$dtbo" /fragment@0/__overlay__/orientd_sample_clock_pins brcm,function)" = 0 ] || fail "the sample-clock pin is not an input"
[ "$(fdtget "$dtbo" /fragment@3/__overlay__/can@0 compatible)" = microchip,mcp2518fd ] || fail "no MCP2518FD on spi1"
[ "$(fdtget "$dtbo" /fragment@2/__overlay__/orientd-can-osc clock-frequency)" = 40000000 ] || fail "CAN oscillator not 40 MHz"
[ "$(value can interface)" = can0 ] || fail "can.interface is not can0 (the first CAN controller)"
echo "board_overlay_test: overlay compiles cleanly; base-tree labels: $fixups; ADC spidev0.0 mode 1 at ≤ $max_hz Hz (adc.speed_hz $speed); sample clock GPIO $line; MCP2518FD can0"
