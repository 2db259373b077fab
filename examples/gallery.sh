#!/bin/sh
# gallery.sh - run the examples of the registry examples/gallery.txt, check
# what they write, and publish their images as the README's gallery.
#
#   gallery.sh run BUILD OUT      run every registered program (BUILD/<program> OUT),
#                                 fetching the data the mri ones need first; fails
#                                 when a program fails or does not write its images
#                                 at their size.  A program whose data cannot be
#                                 fetched is skipped, with a message.
#   gallery.sh check BUILD OUT    the same, and also fails when an example source
#                                 examples/<group>/<program>.c is not registered or
#                                 a registered program has no source (the ctest)
#   gallery.sh publish OUT        copy the registered images from OUT into
#                                 docs/gallery/ (removing any other PNG there) and
#                                 rewrite the README.md section between
#                                 <!-- gallery:begin --> and <!-- gallery:end -->
#
# make run = `gallery.sh run`, make gallery = make run + `gallery.sh publish`.
set -eu

root=$(cd "$(dirname "$0")/.." && pwd)
registry=$root/examples/gallery.txt

usage() { echo "usage: gallery.sh run|check BUILD OUT | publish OUT" >&2; exit 2; }

# the registry as tab-separated lines: program images figure needs caption
entries() {
    awk -F'|' '
        /^[ \t]*(#|$)/ { next }
        NF != 5 { printf "gallery.txt:%d: %d fields, not 5\n", NR, NF > "/dev/stderr"; bad = 1; next }
        {
            for (i = 1; i <= 5; i++) { gsub(/^[ \t]+|[ \t]+$/, "", $i); gsub(/\t/, " ", $i) }
            print $1 "\t" $2 "\t" $3 "\t" $4 "\t" $5
        }
        END { exit bad }' "$registry"
}

field() { printf '%s\n' "$1" | cut -f "$2"; }

# width x height of a PNG file, from its IHDR chunk
png_size() {
    od -An -tu1 -j16 -N8 "$1" 2>/dev/null |
        awk 'NF == 8 { printf "%dx%d\n", $1 * 16777216 + $2 * 65536 + $3 * 256 + $4,
                                          $5 * 16777216 + $6 * 65536 + $7 * 256 + $8 }'
}

now() { date +%s.%N 2>/dev/null || date +%s; }

# the source of each registered program must exist, and each source be registered
check_sources() {
    status=0
    list=$(entries | cut -f 1)
    for p in $list; do
        group=${p%%_*}
        [ -f "$root/examples/$group/$p.c" ] || { echo "gallery: $p is registered but examples/$group/$p.c is missing"; status=1; }
    done
    for src in "$root"/examples/*/*.c; do
        p=$(basename "$src" .c)
        printf '%s\n' "$list" | grep -qx "$p" || { echo "gallery: examples/${src#"$root"/examples/} is not in examples/gallery.txt"; status=1; }
    done
    return $status
}

# run BUILD OUT: every program, then its images checked
run() {
    build=$1 out=$2
    mkdir -p "$out"
    fail=0 skipped="" mri=""
    start=$(now)
    tab=$(printf '\t')
    entries >"$out/.gallery.$$"
    while IFS=$tab read -r prog images figure needs caption; do
        if [ "$needs" = mri ] && [ -z "$mri" ]; then
            if sh "$root/examples/mri/fetch.sh" "$out"; then mri=yes; else mri=no; fi
        fi
        if [ "$needs" = mri ] && [ "$mri" = no ]; then
            echo "== $prog: skipped, the MRI data could not be fetched (examples/mri/fetch.sh $out)"
            skipped="$skipped $prog"
            continue
        fi
        for spec in $images; do rm -f "$out/${spec%=*}"; done
        t0=$(now)
        rc=0
        "$build/$prog" "$out" </dev/null || rc=$?
        if [ $rc -ne 0 ]; then
            echo "== $prog: FAILED (exit status $rc)"
            fail=1
            continue
        fi
        t=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }')
        bad=""
        for spec in $images; do
            img=${spec%=*} want=${spec#*=}
            if [ ! -s "$out/$img" ]; then
                bad="$bad $img missing or empty;"
            elif [ "$(png_size "$out/$img")" != "$want" ]; then
                bad="$bad $img is $(png_size "$out/$img"), not $want;"
            fi
        done
        if [ -n "$bad" ]; then
            echo "== $prog: FAILED:$bad"
            fail=1
        else
            echo "== $prog ($t s): $(echo "$images" | sed 's/=[0-9x]*//g')"
        fi
    done <"$out/.gallery.$$"
    rm -f "$out/.gallery.$$"
    total=$(awk -v a="$start" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }')
    [ -z "$skipped" ] || echo "gallery: skipped for want of data:$skipped"
    echo "gallery: $total s; images and datasets are in $out/"
    return $fail
}

# publish OUT: docs/gallery/ and the README section
publish() {
    out=$1 dest=$root/docs/gallery
    mkdir -p "$dest"
    tab=$(printf '\t')
    keep=""
    entries >"$out/.gallery.$$"
    while IFS=$tab read -r prog images figure needs caption; do
        for spec in $images; do
            img=${spec%=*}
            if [ -s "$out/$img" ]; then
                cp "$out/$img" "$dest/$img"
            elif [ ! -s "$dest/$img" ]; then
                echo "gallery: $out/$img is missing (run make run first)" >&2
            else
                echo "gallery: $out/$img is missing: docs/gallery keeps the old one" >&2
            fi
            size=$(wc -c <"$dest/$img" 2>/dev/null || echo 0)
            [ "$size" -le 61440 ] || echo "gallery: docs/gallery/$img is $size bytes (> 60 KB)" >&2
            keep="$keep $img"
        done
    done <"$out/.gallery.$$"
    for f in "$dest"/*.png; do
        [ -e "$f" ] || continue
        case " $keep " in *" $(basename "$f") "*) ;; *) rm -f "$f"; echo "gallery: removed stale $f" ;; esac
    done

    section=$out/.gallery-section.$$
    {
        echo "<!-- gallery:begin -->"
        echo "<!-- generated by \`make gallery\` from examples/gallery.txt: edit that, not this -->"
        echo ""
        echo "| image | program |"
        echo "|---|---|"
        while IFS=$tab read -r prog images figure needs caption; do
            group=${prog%%_*}
            cell=""
            n=$(echo "$images" | wc -w)
            width=$([ "$n" -gt 1 ] && echo 160 || echo 240)
            for spec in $images; do
                img=${spec%=*}
                cell="$cell<img src=\"docs/gallery/$img\" width=\"$width\" alt=\"$img\">"
            done
            fig=""
            [ "$figure" = - ] || fig=" (Figure $figure)"
            data=""
            [ "$needs" != mri ] || data=" Its data, VolPack's \`brainsmall.den\`, is fetched by \`make run\`."
            echo "| $cell | [\`$prog\`](examples/$group/$prog.c)$fig: $caption.$data |"
        done <"$out/.gallery.$$"
        echo ""
        echo "<!-- gallery:end -->"
    } >"$section"
    rm -f "$out/.gallery.$$"

    readme=$root/README.md
    if grep -q '^<!-- gallery:begin -->' "$readme" && grep -q '^<!-- gallery:end -->' "$readme"; then
        awk -v sec="$section" '
            /^<!-- gallery:begin -->/ { while ((getline l < sec) > 0) print l; skip = 1; next }
            /^<!-- gallery:end -->/ { skip = 0; next }
            !skip { print }' "$readme" >"$readme.new"
    else
        { cat "$readme"; echo ""; echo "## Gallery"; echo ""; cat "$section"; } >"$readme.new"
    fi
    mv "$readme.new" "$readme"
    rm -f "$section"
    echo "gallery: docs/gallery/ and the gallery of README.md are up to date"
}

[ $# -ge 1 ] || usage
case $1 in
run) [ $# -eq 3 ] || usage; run "$2" "$3" ;;
check)
    [ $# -eq 3 ] || usage
    s=0
    check_sources || s=1
    run "$2" "$3" || s=1
    exit $s
    ;;
publish) [ $# -eq 2 ] || usage; publish "$2" ;;
*) usage ;;
esac
