# Sourced by the suites that check a plot as an engineer sees it: the SVG
# rendered to PNG (rsvg-convert) and its marks counted by colour where
# they belong. Needs PNG_COUNT (tests/plots/png_count) and the suite's
# ok/bad.

# render SVG: SVG.png beside it; 0 when rsvg-convert drew it.
render() { rsvg-convert "$1" -o "$1.png" 2>"$1.render.err" && [ -s "$1.png" ]; }

# mark PNG X0 Y0 X1 Y1 RRGGBB MIN WHAT: at least MIN pixels of the colour
# within the rectangle (pixels, the SVG's own).
mark() {
    n=$("$PNG_COUNT" "$1" "$2" "$3" "$4" "$5" "$6" 2>&1)
    case $n in
    '' | *[!0-9]*) bad "$8: png_count: $n" ;;
    *) [ "$n" -ge "$7" ] && ok || bad "$8: $n pixels of #$6 in ($2,$3)-($4,$5), fewer than $7" ;;
    esac
}

# no_mark PNG X0 Y0 X1 Y1 RRGGBB WHAT: none of the colour there (but
# for a few pixels where two other colours' edges blend into it).
no_mark() {
    n=$("$PNG_COUNT" "$1" "$2" "$3" "$4" "$5" "$6" 2>&1)
    case $n in
    '' | *[!0-9]*) bad "$7: png_count: $n" ;;
    *) [ "$n" -le 5 ] && ok || bad "$7: $n pixels of #$6 in ($2,$3)-($4,$5)" ;;
    esac
}
