#!/usr/bin/env bash
# Licensed under the Apache License, Version 2.0 (LICENSE).
#
# The packages follow Debian's conventions: lintian reports no error and no warning on the
# package and its -dbgsym (an override, if ever needed, goes in packaging/ with a comment that
# justifies it), and dpkg-deb --info shows the architecture asked for, the shared-library
# dependencies of that architecture and adduser. Also: the programs are stripped and their
# debug symbols are in the -dbgsym under their build ID; each program has a manual page that
# carries its --help; the changelog and the machine-readable copyright are where Debian wants them.
#   tests/deploy/deb_lintian_test.sh DEB DDEB ARCH
set -euo pipefail
deb=$1; ddeb=$2; arch=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -f "$deb" ] && [ -f "$ddeb" ] || fail "no package $deb / $ddeb"
info=$(dpkg-deb --info "$deb")
field() { sed -nE "s/^ $1: (.*)/\1/p" <<< "$info"; }
echo "$arch: $(field Package) $(field Version) $(field Architecture); Depends: $(field Depends)"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture $(field Architecture), want $arch"
depends=$(field Depends)
names=" $(sed -E 's/ \([^)]*\)//g; s/,//g' <<< "$depends") "  # the package names alone
for d in libc6 libstdc++6 libsystemd0 libgpiod2 libtomlplusplus3 adduser; do
  [[ "$names" == *" $d "* ]] || fail "Depends lacks $d: $depends"
done
grep -q "^ Maintainer: .*@localhost" <<< "$info" && fail "Maintainer is a localhost address"
[ "$(dpkg-deb --field "$ddeb" Architecture)" = "$arch" ] || fail "the dbgsym is not $arch"
[ "$(dpkg-deb --field "$ddeb" Package)" = "orientd-dbgsym" ] || fail "the dbgsym package is not orientd-dbgsym"

# lintian: errors and warnings fail; info and pedantic notes are printed.
out=$(lintian --allow-root --fail-on none --display-info "$deb" "$ddeb" 2>&1 || true)
[ -n "$out" ] && echo "$out"
if grep -qE "^[EW]: " <<< "$out"; then fail "lintian: $(grep -cE '^[EW]: ' <<< "$out") errors or warnings on the $arch packages"; fi

# Contents: stripped programs, symbols by build ID, manual pages with the --help text.
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
dpkg-deb -x "$deb" "$tmp/pkg"; dpkg-deb -x "$ddeb" "$tmp/dbg"
case "$arch" in amd64) machine="x86-64" ;; arm64) machine="ARM aarch64" ;; *) machine="" ;; esac
for p in orientd orientd-sim orientd-eval; do
  bin=$tmp/pkg/usr/bin/$p
  file "$bin" | grep -q "$machine" || fail "$p is not a $arch program: $(file "$bin")"
  file "$bin" | grep -q "stripped" && ! file "$bin" | grep -q "not stripped" || fail "$p is not stripped: $(file "$bin")"
  id=$(file "$bin" | sed -nE 's/.*BuildID\[sha1\]=([0-9a-f]+).*/\1/p')
  [ -n "$id" ] || fail "$p has no build ID"
  [ -f "$tmp/dbg/usr/lib/debug/.build-id/${id:0:2}/${id:2}.debug" ] || fail "no debug symbols for $p (build ID $id)"
  man=$tmp/pkg/usr/share/man/man1/$p.1.gz
  [ -f "$man" ] || fail "no manual page for $p"
  zcat "$man" | grep -q "^\.TH \"\?${p^^}" || fail "$p.1 has no .TH header"
done
# The daemon's page carries every sub-command's own --help.
page=$(zcat "$tmp/pkg/usr/share/man/man1/orientd.1.gz")
for sub in run latency status can-decode feed-trackers can-command replay check-config config-doc; do
  grep -q "^\.SS $sub$" <<< "$page" || fail "orientd.1 has no section for '$sub'"
done
grep -q -- "--no-frames" <<< "$page" || fail "orientd.1 lacks run's options (--no-frames)"
zcat "$tmp/pkg/usr/share/doc/orientd/changelog.gz" | head -1 | grep -q "^orientd ($(field Version))" || fail "changelog.gz does not start with this version"
head -1 "$tmp/pkg/usr/share/doc/orientd/copyright" | grep -q "^Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/" ||
  fail "copyright is not machine-readable (DEP-5)"
echo "deb_lintian_test: $arch package and dbgsym lintian-clean; $(field Architecture), Depends: $depends; 3 programs stripped with symbols by build ID and a manual page each"
