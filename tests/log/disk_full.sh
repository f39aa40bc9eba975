#!/bin/bash
# disk_full.sh PROBE PYTHON3 CHECKER WORKDIR: runs disk_full_probe on a 512 KiB tmpfs mounted in a
# private mount namespace (the mount vanishes with the test) and checks the log on the still
# full filesystem. Needs root (unshare -m, mount); exits 77 (CTest SKIP_RETURN_CODE) otherwise.
set -u
[ $# -eq 4 ] || { echo "usage: disk_full.sh PROBE PYTHON3 CHECKER WORKDIR" >&2; exit 2; }
probe=$1 python=$2 checker=$3 work=$4
if [ "$(id -u)" != 0 ] || ! command -v unshare > /dev/null; then
  echo "disk_full.sh: SKIP: needs root and unshare to mount a private tmpfs"
  exit 77
fi
if [ "${HDRIVE_DISK_FULL_INNER:-}" != 1 ]; then
  mkdir -p "$work/fs" || exit 1
  HDRIVE_DISK_FULL_INNER=1 exec unshare -m --propagation private bash "$0" "$@"
fi
mount -t tmpfs -o size=512k tmpfs "$work/fs" || { echo "disk_full.sh: cannot mount a tmpfs on $work/fs" >&2; exit 1; }
out=$("$probe" "$work/fs")
rc=$?
[ $rc -eq 0 ] || { echo "disk_full.sh: the probe exited $rc (0 after a disk-full failure): $out" >&2; exit 1; }
ls -l "$work/fs"
df -k "$work/fs" | tail -1
"$python" "$checker" "$work/fs/run.db" "$out"
