#!/usr/bin/env bash
# The Debian package on this machine (root): build it with CPack, install it with apt, check the
# unit (systemd-analyze verify and the offline security exposure, target ≤ 2.0), the system user,
# the config and the binary; then remove and purge it with apt and check nothing is left.
# Usage: tests/deploy/deb_test.sh [DEB]   (from anywhere; needs root and no orientd package installed;
#   without DEB it builds one with scripts/build-deb)
set -euo pipefail
cd "$(dirname "$0")/../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || fail "needs root (apt install)"
if dpkg-query -W -f='${Status}' orientd 2>/dev/null | grep -q "install ok"; then
  fail "an orientd package is already installed; remove it first"
fi
deb=${1:-}
[ -n "$deb" ] || deb=$(scripts/build-deb | tail -1)
[ -f "$deb" ] || fail "no package built"
deb=$(realpath "$deb")  # apt takes a local package by a path with a slash
echo "--- package $deb"
dpkg-deb --info "$deb" | sed -n '/Package:/,/Description:/p'
export DEBIAN_FRONTEND=noninteractive
apt-get install -y -qq "$deb" > /tmp/orientd-deb-install.log 2>&1 || { cat /tmp/orientd-deb-install.log; fail "apt install"; }
for f in /usr/bin/orientd /usr/bin/orientd-sim /usr/bin/orientd-eval /etc/orientd/orientd.toml /etc/orientd/default.toml \
         /lib/systemd/system/orientd.service /usr/lib/sysusers.d/orientd.conf /usr/share/doc/orientd/orientd.dbc; do
  [ -e "$f" ] || fail "$f not installed"
done
getent passwd orientd > /dev/null || fail "no orientd user after install"
/usr/bin/orientd check-config /etc/orientd/orientd.toml > /dev/null || fail "shipped service config does not load"
systemd-analyze verify /lib/systemd/system/orientd.service 2>&1 | tee /tmp/orientd-verify.txt
[ ! -s /tmp/orientd-verify.txt ] || fail "systemd-analyze verify reported problems"
score=$(systemd-analyze security --offline=true /lib/systemd/system/orientd.service 2>&1 | awk '/Overall exposure level/ {print $(NF-2)}')
echo "exposure $score"
awk -v s="$score" 'BEGIN { exit !(s <= 2.0) }' || fail "exposure $score above 2.0"
apt-get remove -y -qq orientd > /dev/null 2>&1 || fail "apt remove"
[ ! -e /usr/bin/orientd ] || fail "/usr/bin/orientd left after remove"
[ -e /etc/orientd/orientd.toml ] || fail "conffile removed by remove (only purge should)"
apt-get purge -y -qq orientd > /dev/null 2>&1 || fail "apt purge"
[ ! -e /etc/orientd ] || fail "/etc/orientd left after purge"
[ ! -e /lib/systemd/system/orientd.service ] || fail "unit left after purge"
echo "deb_test: install, verify (exposure $score), remove and purge all clean"
