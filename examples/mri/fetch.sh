#!/bin/sh
# fetch.sh DIR - put the MRI head of VolPack's examples, brainsmall.den
# (128 x 128 x 84 voxels, 8-bit densities), into DIR for the mri_*
# examples.  The data is not part of vlib: it comes from Debian's
# libvolpack1-dev package, fetched with `apt-get download` and unpacked
# with `dpkg-deb -x` (nothing is installed).  Nothing is done when
# DIR/brainsmall.den is there already; an installed libvolpack1-dev is
# used as it is.  Exit status 1, with apt's message, when the package
# cannot be had (no network, no package lists and not root).
set -eu
[ $# -eq 1 ] || { echo "usage: fetch.sh DIR" >&2; exit 2; }
dir=$1
name=brainsmall.den
docs=usr/share/doc/libvolpack1-dev/examples
mkdir -p "$dir"
[ -s "$dir/$name" ] && exit 0

# copy SRC (name.den or name.den.gz) to DIR/brainsmall.den
take() {
    if [ -f "$1/$name" ]; then
        cp "$1/$name" "$dir/$name.part"
    elif [ -f "$1/$name.gz" ]; then
        gzip -dc "$1/$name.gz" >"$dir/$name.part"
    else
        return 1
    fi
    mv "$dir/$name.part" "$dir/$name"
}

take "/$docs" 2>/dev/null && exit 0

tmp=$(mktemp -d "${TMPDIR:-/tmp}/vlib-mri.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
download() { (cd "$tmp" && apt-get download -q libvolpack1-dev >"$tmp/log" 2>&1); }
# a fresh machine may have no package lists yet: root can make them
if ! download; then
    [ "$(id -u)" = 0 ] && apt-get update -qq >/dev/null 2>&1 && download || {
        echo "fetch.sh: cannot download libvolpack1-dev (for $name):" >&2
        cat "$tmp/log" >&2
        exit 1
    }
fi
dpkg-deb -x "$tmp"/libvolpack1-dev_*.deb "$tmp/x"
take "$tmp/x/$docs" || { echo "fetch.sh: no $name in libvolpack1-dev" >&2; exit 1; }
echo "fetch.sh: $dir/$name from libvolpack1-dev"
