#!/usr/bin/env bash
# Calibrates the team experiments' simulated world (team::TEAM_SENSOR, team::FOUND_THRESHOLD,
# team::LOOK_INTERVAL, team::TABLE1_DECOYS) on the paper's two baseline rows of Table 1, Random and
# Heuristic. Proposed is never run here. For each candidate world it runs
#   objsearch experiment team-table1 --methods random,heuristic --seed S --decoys … --look-interval … \
#     --sigma … --range … --eta … --false-positive … --locate-sigma … --threshold …
# (1000 trials per row) and appends one line to core/team/data/calibration_baseline_rows.csv: the candidate,
# its eight accuracies (Random, then Heuristic, at distance 0.5, 1.0, 1.5, 2.0), sse (the sum of the squared
# gaps to the paper's eight numbers) and max_gap (the largest gap). Neither baseline uses the trained
# policy, so the baseline is trained with one gradient step (--iterations 1) to save time.
#
# Fixed beforehand, not searched: false positives 0.002 (models.md: "false positives rare"), the prior bump
# mass 0.2 (the paper's "Gaussian bias (20 %)"), 360° field of view, β_block 0.05.
#
# Usage (from the repository root, after `cargo build --release`; each round takes a few minutes; set
# OBJSEARCH to run another binary):
#   scripts/calibrate-team-world.sh screen     # round 1: 300 random candidates on seed 1
#   scripts/calibrate-team-world.sh local      # round 2: 102 perturbations (34 each) of round 1's best 3, seed 1
#   scripts/calibrate-team-world.sh confirm    # round 3: the best 10 of rounds 1–2 on seeds 2 and 3
#   scripts/calibrate-team-world.sh best [N]   # candidates run on seeds 1–3, by mean sse, best first
# The candidates are drawn by Python's `random` with fixed seeds, so a rerun draws the same ones.
set -euo pipefail

cd "$(dirname "$0")/.."
BIN=${OBJSEARCH:-target/release/objsearch}
CSV=core/team/data/calibration_baseline_rows.csv
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
HEADER=round,seed,decoys,look_interval,sigma,range,eta,fp,locate_sigma,threshold,r05,r10,r15,r20,h05,h10,h15,h20,sse,max_gap

# run ROUND SEED DECOYS LOOK_INTERVAL SIGMA RANGE ETA FP LOCATE_SIGMA THRESHOLD: one candidate on one seed.
run() {
    local round=$1 seed=$2 decoys=$3 interval=$4 sigma=$5 range=$6 eta=$7 fp=$8 locate=$9 threshold=${10}
    "$BIN" experiment team-table1 --methods random,heuristic --iterations 1 --out "$OUT" --seed "$seed" \
        --decoys "$decoys" --look-interval "$interval" --sigma "$sigma" --range "$range" --eta "$eta" \
        --false-positive "$fp" --locate-sigma "$locate" --threshold "$threshold" >/dev/null 2>&1
    awk -F, -v row="$round,$seed,$decoys,$interval,$sigma,$range,$eta,$fp,$locate,$threshold" '
        BEGIN { split("0.033 0.171 0.382 0.537 0.079 0.334 0.549 0.817", paper, " ") }
        $1 == "Random" || $1 == "Heuristic" {
            k++; a[k] = $3; gap = $3 - paper[k]; sse += gap ^ 2
            if (gap < 0) gap = -gap
            if (gap > max) max = gap
        }
        END {
            if (k != 8) { print "calibrate: expected 8 accuracies in table1.csv, got " k > "/dev/stderr"; exit 1 }
            printf "%s", row; for (i = 1; i <= 8; i++) printf ",%.3f", a[i]; printf ",%.4f,%.3f\n", sse, max
        }
    ' "$OUT/table1.csv" | tee -a "$CSV" >&2
}

# Candidates run on seed 1, best (least sse) first: "decoys interval sigma range eta fp locate threshold".
best_seed1() {
    awk -F, 'NR > 1 && $2 == 1 { print $19, $3, $4, $5, $6, $7, $8, $9, $10 }' "$CSV" |
        sort -g | head -n "$1" | cut -d' ' -f2-
}

mkdir -p "$(dirname "$CSV")"
[ -f "$CSV" ] || echo "$HEADER" >"$CSV"
case "${1:-}" in
screen)
    python3 - <<'EOF' | while read -r c; do run 1 1 $c; done
import random
r = random.Random(1)
for _ in range(300):
    print(r.choice([2, 3, 4, 5, 6, 8]), r.choice([0, 1, 2, 3]), round(r.uniform(1, 7), 2),
          r.choice([2, 3, 4, 6, 8, 10, 12]), round(r.uniform(0.3, 1), 2), 0.002,
          r.choice([0, 0.25, 0.5, 0.75, 1]), r.choice([0.8, 0.9, 0.95]))
EOF
    ;;
local)
    best_seed1 3 | python3 -c '
import random, sys
r = random.Random(2)
for line in sys.stdin:
    d, i, s, g, e, fp, loc, t = line.split()
    for _ in range(34):
        print(max(2, int(d) + r.choice([-2, -1, 0, 0, 1, 2])), i,
              round(max(1.0, float(s) * r.uniform(0.85, 1.2)), 2),
              max(2, int(g) + r.choice([-2, -1, 0, 0, 1, 2])),
              round(min(1.0, max(0.3, float(e) * r.uniform(0.85, 1.15))), 2), fp,
              r.choice([float(loc), float(loc), 0.25, 0.5, 0.75]), r.choice([float(t), 0.8, 0.9, 0.95]))
' | while read -r c; do run 2 1 $c; done
    ;;
confirm)
    best_seed1 10 | while read -r c; do
        for seed in 2 3; do run 3 "$seed" $c; done
    done
    ;;
best)
    awk -F, 'NR > 1 {
            key = $3 " " $4 " " $5 " " $6 " " $7 " " $8 " " $9 " " $10
            sse[key] += $19; seeds[key] = seeds[key] " " $2; n[key]++
        }
        END { for (k in n) if (n[k] >= 3) printf "%.4f  %s  (seeds%s)\n", sse[k] / n[k], k, seeds[k] }' "$CSV" |
        sort -g | head -n "${2:-10}"
    ;;
*)
    sed -n '2,/^set -euo/p' "$0" | sed '$d'
    exit 2
    ;;
esac
