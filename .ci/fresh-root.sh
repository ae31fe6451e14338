#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Fresh Debian 12 roots for CI (sourced by .ci/run; usable alone, as root):
#   bash .ci/fresh-root.sh base            build the cached base tarball only
#   bash .ci/fresh-root.sh run NAME CMD    unpack a fresh root, clone this checkout's
#                                          HEAD into /root/project, run CMD there
# The base is `debootstrap --variant=minbase bookworm` + build-essential + git, nothing
# else, built once and kept as $SKERRY_CI_CACHE/base.tgz (default ~/.cache/skerry-ci).
# Downloaded .deb files are kept in $SKERRY_CI_CACHE/apt-NAME, one per root name (roots
# run side by side and apt locks its archive folder), bind-mounted as the root's
# /var/cache/apt/archives, so later runs do not fetch them again; what a root has
# installed is still only what its own commands installed.
set -euo pipefail

FR_CACHE="${SKERRY_CI_CACHE:-$HOME/.cache/skerry-ci}"
FR_BASE="$FR_CACHE/base.tgz"
FR_REPO="$(git -C "$(dirname "${BASH_SOURCE[0]}")/.." rev-parse --show-toplevel)"

fr_mirror() {
  local m
  m=$(sed -n 's/^URIs:[[:space:]]*//p' /etc/apt/sources.list.d/*.sources 2>/dev/null | grep -v security | head -1 || true)
  [ -n "$m" ] || m=$(awk '$1=="deb" && $3=="bookworm"{print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
  echo "${m:-http://deb.debian.org/debian}"
}

fr_base() {
  mkdir -p "$FR_CACHE"
  [ -f "$FR_BASE" ] && return 0
  command -v debootstrap >/dev/null || {
    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap; }
  local r="$FR_CACHE/mk.$$"
  rm -rf "$r"
  echo "fresh-root: building the base root (debootstrap minbase bookworm, once)"
  debootstrap --variant=minbase bookworm "$r" "$(fr_mirror)" >"$FR_CACHE/debootstrap.log" 2>&1 ||
    { tail -20 "$FR_CACHE/debootstrap.log"; return 1; }
  cp /etc/resolv.conf "$r/etc/"
  mount -t proc proc "$r/proc"
  chroot "$r" bash -c 'export DEBIAN_FRONTEND=noninteractive; apt-get update -q &&
    apt-get install -y -q --no-install-recommends build-essential git ca-certificates && apt-get clean' \
    >"$FR_CACHE/base-apt.log" 2>&1 || { umount "$r/proc"; tail -20 "$FR_CACHE/base-apt.log"; return 1; }
  umount "$r/proc"
  tar -C "$r" -czf "$FR_BASE.tmp" . && mv "$FR_BASE.tmp" "$FR_BASE"
  rm -rf "$r"
}

# Each root lives in its own tmpfs (SKERRY_CI_ROOT_SIZE, default 8g; a root with the
# packages and a build takes about 2.5 GB): unpacking and dpkg skip the disk, and
# dropping a root is an umount instead of deleting some 100,000 files (minutes on a
# loaded disk).
FR_ROOTS=()
fr_drop() {  # fr_drop ROOT
  umount "$1/var/cache/apt/archives" 2>/dev/null || true
  umount "$1/proc" 2>/dev/null || true
  umount "$1" 2>/dev/null || rm -rf --one-file-system "$1"
  rmdir "$1" 2>/dev/null || true
}
fr_cleanup() {
  local r
  for r in "${FR_ROOTS[@]}"; do [ -d "$r" ] && fr_drop "$r"; done
  FR_ROOTS=()
}

# fr_new NAME: a fresh root with the project cloned; its path in FR_ROOT (not printed:
# FR_ROOTS must grow in this shell for the cleanup)
fr_new() {
  local r
  r=$(mktemp -d "/tmp/skerry-ci-$1.XXXXXX")
  FR_ROOTS+=("$r")
  mount -t tmpfs -o "size=${SKERRY_CI_ROOT_SIZE:-8g},mode=755" tmpfs "$r"
  tar -C "$r" -xzf "$FR_BASE"
  cp /etc/resolv.conf "$r/etc/"
  git clone -q "$FR_REPO" "$r/root/project"
  mount -t proc proc "$r/proc"
  mkdir -p "$FR_CACHE/apt-$1/partial"
  mount --bind "$FR_CACHE/apt-$1" "$r/var/cache/apt/archives"
  FR_ROOT=$r
}

# fr_sh ROOT CMD: run CMD in the project folder of ROOT (a login-like clean environment)
fr_sh() {
  chroot "$1" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    LANG=C.UTF-8 bash -c "cd /root/project && $2"
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  case "${1:-}" in
    base) fr_base ;;
    run)  fr_base; trap fr_cleanup EXIT; fr_new "$2"; fr_sh "$FR_ROOT" "$3" ;;
    *)    echo "usage: $0 base | run NAME CMD" >&2; exit 2 ;;
  esac
fi
