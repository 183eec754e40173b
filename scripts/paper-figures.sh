#!/bin/sh
# Reproduces the paper's figures with the full model: every paper_*.ini
# scenario and the Fig. 4 sweeps, into OUT (default out/figures), and prints
# the key figures quoted in the README as a Markdown table.
set -eu
SWIM=${SWIM:-bin/swim}
OUT=${1:-out/figures}
mkdir -p "$OUT"

row() { # scenario name -> one table row from simulate's summary
    f=scenarios/$1.ini
    "$SWIM" simulate "$f" -o "$OUT/$1.csv" --svg "$OUT/$1.svg" 2>"$OUT/$1.txt"
    awk -v name="$1" '
        /^simulated/ { t = $4; x = $8; y = $12; th = $16 }
        /^last cycle/ { mh = $5; chg = $8; r = "-";
                        if (match($0, /radius [0-9.e+-]+/)) r = substr($0, RSTART + 7, RLENGTH - 7) }
        END { printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", name, t, x, y, th, mh, chg, r }
    ' "$OUT/$1.txt"
}

echo "| scenario | time (s) | x end (m) | y end (m) | theta end (deg) | last cycle-mean heading (deg) | heading change (deg/cycle) | turn radius (m) |"
echo "|---|---|---|---|---|---|---|---|"
for s in paper_fig3 paper_fig6_slow paper_fig6_fast paper_fig7; do row "$s"; done
# Fig. 3: lateral oscillation and heading rocking
awk -F, 'NR > 1 { if ($2 > mx) mx = $2; if ($2 < mn) mn = $2 }
         END { printf "\nFig. 3: x stays within [%.4f, %.4f] m while y advances monotonically.\n", mn, mx }' "$OUT/paper_fig3.csv"
awk -F, 'NR > 2 && $3 < prev - 1e-12 { bad = 1 } NR > 1 { prev = $3 }
         END { print (bad ? "y is NOT monotonic" : "y is monotonic over every sample.") }' "$OUT/paper_fig3.csv"
awk -F, 'NR > 1 { d = sqrt($2 * $2 + $3 * $3); if ($3 > ymax) ymax = $3; last = d }
         END { printf "Fig. 7: out to y = %.3f m, back to %.3f m from the start.\n", ymax, last }' "$OUT/paper_fig7.csv"

"$SWIM" sweep scenarios/paper_fig4.ini -p robot.inertia_ratio --from 0.1 --to 1 --steps 10 \
    -o "$OUT/fig4a_inertia.csv" --svg "$OUT/fig4a_inertia.svg"
"$SWIM" sweep scenarios/paper_fig4.ini -p robot.flap_length --from 0.05 --to 1 --steps 20 \
    -o "$OUT/fig4b_flap_length.csv" --svg "$OUT/fig4b_flap_length.svg"
for f in fig4a_inertia fig4b_flap_length; do
    echo
    echo "$f: value | mean forward speed (m/s) | max forward speed (m/s) | theta amplitude (deg)"
    awk -F, 'NR > 1 { printf "%s | %.4f | %.4f | %.2f\n", $1, $2, $3, $4 * 180 / 3.141592653589793 }' "$OUT/$f.csv"
done
echo
echo "outputs in $OUT/"
