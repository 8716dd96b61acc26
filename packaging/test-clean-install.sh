#!/usr/bin/env bash
# Install the Debian package on a clean Debian 12 (a minbase debootstrap chroot), solve the
# bundled scene with the installed maxload-cli, then remove every scene file the package put on
# disk and have the installed app open each example from File > Open example (its compiled-in
# copies; offscreen, no display needed). Needs root, debootstrap and Debian's archive.
# Usage: packaging/test-clean-install.sh build/maxload_0.1.0_amd64.deb
set -euo pipefail
deb=$(readlink -f "$1")
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
debootstrap --variant=minbase bookworm "$root" http://deb.debian.org/debian > "$root.log" 2>&1
cp "$deb" "$root/tmp/maxload.deb"
chroot "$root" bash -c 'apt-get update -q > /dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q /tmp/maxload.deb > /dev/null &&
  cd /tmp && maxload-cli solve /usr/share/maxload/scenes/puma_tracked.json --quiet &&
  rm -r /usr/share/maxload/scenes &&
  QT_QPA_PLATFORM=offscreen maxload --no-3d --check-examples'
