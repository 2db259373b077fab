#!/bin/sh
# fetch-debs.sh DEST PKG... - download Debian packages (apt-get download)
# and unpack each into DEST/PKG, for the io tests that read real files.
# Cached: a package already unpacked in DEST is not fetched again, and
# concurrent runs wait for each other (flock).  Nothing is installed.
# Exit status 1, with apt's message, when a package cannot be downloaded
# (no network, no package lists): the tests that need it must fail, not
# pass without having read the files.
set -eu
[ $# -ge 2 ] || { echo "usage: fetch-debs.sh DEST PKG..." >&2; exit 2; }
dest=$1
shift
mkdir -p "$dest"
exec 9>"$dest/.lock"
flock 9

missing=""
for pkg in "$@"; do
    [ -f "$dest/$pkg/.unpacked" ] || missing="$missing $pkg"
done
[ -n "$missing" ] || exit 0

tmp=$(mktemp -d "$dest/.fetch.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# one apt-get for all of them: it downloads in parallel
download() {
    # shellcheck disable=SC2086 # the package names are words
    (cd "$tmp" && apt-get download -q $missing >"$tmp/log" 2>&1)
}
# a fresh machine may have no package lists yet: root can make them
if ! download && [ "$(id -u)" = 0 ]; then
    apt-get update -qq >/dev/null 2>&1 || true
    download || true
fi
for pkg in $missing; do
    if ! ls "$tmp/${pkg}_"*.deb >/dev/null 2>&1; then
        echo "fetch-debs.sh: cannot download $pkg:" >&2
        cat "$tmp/log" >&2
        exit 1
    fi
    rm -rf "${dest:?}/$pkg"
    dpkg-deb -x "$tmp/${pkg}_"*.deb "$dest/$pkg"
    touch "$dest/$pkg/.unpacked"
done
