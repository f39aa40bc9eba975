#!/usr/bin/env bash
# package.deb_clean_root: the .deb (cpack -G DEB in the build folder) installed with apt in a
# clean Debian 12 root (debootstrap --variant=minbase, from the machine's own apt sources), then
# `hdrive --help` and a lockstep demo there, plots included. Downloads the base system and the
# package's dependencies (a few minutes): label `deb`, left out of scripts/test's default run
# (scripts/test -L deb runs it).
#   deb_clean_root.sh BUILD DOMAIN
set -euo pipefail
BUILD=$1 DOMAIN=$2
fail() { echo "FAIL: $*"; exit 1; }
[[ $(id -u) -eq 0 ]] || { echo "SKIP: needs root (debootstrap, chroot)"; exit 77; }
command -v debootstrap > /dev/null || fail "debootstrap is missing (scripts/setup installs it)"
ROOT=$(mktemp -d /var/tmp/hdrive-deb-root.XXXXXX)
cleanup() {
  umount "$ROOT/proc" "$ROOT/dev" 2> /dev/null || true
  mountpoint -q "$ROOT/dev" || rm -rf --one-file-system "$ROOT"
}
trap cleanup EXIT

(cd "$BUILD" && cpack -G DEB > cpack.log 2>&1) || { cat "$BUILD/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls -t "$BUILD"/hdrive_*_amd64.deb | head -1)
debootstrap --variant=minbase bookworm "$ROOT" http://deb.debian.org/debian > "$ROOT.debootstrap.log" 2>&1 \
  || { tail -20 "$ROOT.debootstrap.log"; fail "debootstrap"; }
rm -f "$ROOT.debootstrap.log"
# The machine's own sources (bookworm, -updates, -security), so the root has the library versions
# the package was built against.
if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
  cp /etc/apt/sources.list.d/debian.sources "$ROOT/etc/apt/sources.list.d/" && rm -f "$ROOT/etc/apt/sources.list"
fi
cp "$deb" "$ROOT/tmp/hdrive.deb"
mount -t proc proc "$ROOT/proc"
mount --bind /dev "$ROOT/dev"
in_root() { chroot "$ROOT" /usr/bin/env -i PATH=/usr/local/bin:/usr/bin:/bin HOME=/root LANG=C.UTF-8 bash -c "$1"; }
in_root "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq /tmp/hdrive.deb" > "$BUILD/deb-apt.log" 2>&1 \
  || { tail -30 "$BUILD/deb-apt.log"; fail "apt-get install ./$(basename "$deb") in the clean root"; }
in_root "hdrive --help" | grep -q "usage: hdrive" || fail "hdrive --help in the clean root"
in_root "cd /tmp && hdrive demo --lockstep --duration 3 --out /tmp/demo --domain $DOMAIN --interface lo --multicast off --peer 127.0.0.1 --shm off" \
  > "$BUILD/deb-demo.log" 2>&1 || { cat "$BUILD/deb-demo.log"; fail "lockstep demo in the clean root"; }
grep -q "samples  *6000 over 3.000 s" "$BUILD/deb-demo.log" || { cat "$BUILD/deb-demo.log"; fail "demo: not 6000 samples"; }
grep -q "log .*(0 sequence gaps)" "$BUILD/deb-demo.log" || { cat "$BUILD/deb-demo.log"; fail "demo: sequence gaps"; }
for f in run.db states.png errors_currents.png servo_errors.png; do
  [[ -s $ROOT/tmp/demo/$f ]] || fail "demo in the clean root wrote no $f"
done
echo "ok: $(basename "$deb") installed by apt in a clean bookworm root; hdrive --help and the lockstep demo ran there"
