#!/usr/bin/env bash
# Calibrates the team experiments' simulated world (team::TEAM_SENSOR, team::FOUND_THRESHOLD) on the paper's
# Random row of Table 1 only: for each candidate sensor, runs
#   objsearch experiment team-table1 --methods random --seed S --sigma … --range … --eta … \
#     --false-positive … --threshold …
# (1000 trials) and appends sigma,range,eta,fp,threshold,seed,a05,a10,a15,a20,sse,round to
# core/team/data/calibration_random_row.csv, sse being the sum over the four distances of the squared gap to
# the paper's Random row. Heuristic and Proposed are never run here. Random does not use the trained policy,
# so the baseline is trained with one gradient step (--iterations 1) to save time; that changes nothing in
# the Random row.
#
# Rounds 1–3 (143 candidates, seeds 1–3) were run before this script existed; their rows carry round 1–3.
# Usage (from the repository root, after `cargo build --release`):
#   scripts/calibrate-team-sensor.sh screen4        # round 4: the noisy-sensor grid below on seed 1
#   scripts/calibrate-team-sensor.sh confirm 4 5 20 # round 5: round 4's best 20 (by sse) on seeds 2 and 3
#   scripts/calibrate-team-sensor.sh screen6        # round 6: around round 5's best, on seed 1
#   scripts/calibrate-team-sensor.sh confirm 6 7 10 # round 7: round 6's best 10 on seeds 2 and 3
#   scripts/calibrate-team-sensor.sh screen8        # round 8: still noisier, on seed 1
#   scripts/calibrate-team-sensor.sh confirm 8 9 8  # round 9: round 8's best 8 on seeds 2 and 3
#   scripts/calibrate-team-sensor.sh screen10       # round 10: the last edges (σ 3, fp 0.3, range 6)
#   scripts/calibrate-team-sensor.sh confirm 10 11 6 # round 11: round 10's best 6 on seeds 2 and 3
#   scripts/calibrate-team-sensor.sh best [N]       # candidates run on seeds 1–3, by mean sse, best first
set -euo pipefail

cd "$(dirname "$0")/.."
BIN=target/release/objsearch
CSV=core/team/data/calibration_random_row.csv
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
PAPER=(0.033 0.171 0.382 0.537)

# run SIGMA RANGE ETA FP THRESHOLD SEED ROUND: one candidate on one seed, appended to the CSV.
run() {
    local sigma=$1 range=$2 eta=$3 fp=$4 threshold=$5 seed=$6 round=$7
    "$BIN" experiment team-table1 --methods random --iterations 1 --out "$OUT" --seed "$seed" \
        --sigma "$sigma" --range "$range" --eta "$eta" --false-positive "$fp" --threshold "$threshold" \
        >/dev/null 2>&1
    awk -F, -v p="${PAPER[*]}" -v row="$sigma,$range,$eta,$fp,$threshold,$seed" -v round="$round" '
        BEGIN { split(p, paper, " ") }
        $1 == "Random" { k++; a[k] = $3; sse += ($3 - paper[k]) ^ 2 }
        END { printf "%s,%.3f,%.3f,%.3f,%.3f,%.4f,%s\n", row, a[1], a[2], a[3], a[4], sse, round }
    ' "$OUT/table1.csv" | tee -a "$CSV" >&2
}

case "${1:-}" in
screen4)
    # Noisy sensors with thresholds that need several detections (the earlier rounds had fp ≤ 0.01).
    for fp in 0.002 0.01 0.03 0.1; do
        for threshold in 0.3 0.5 0.7 0.8 0.9; do
            for eta in 0.6 0.8 0.9; do
                for sigma in 1 1.5 2 3; do
                    for range in 2 3 4 6; do
                        run "$sigma" "$range" "$eta" "$fp" "$threshold" 1 4
                    done
                done
            done
        done
    done
    ;;
screen6)
    # Round 5's best was the noisiest sensor (fp 0.1) with the widest range tried (6) and the lowest
    # threshold (0.3): a small grid beyond those edges.
    for fp in 0.1 0.2; do
        for threshold in 0.2 0.25 0.3; do
            for eta in 0.9 1; do
                for sigma in 2 2.5; do
                    for range in 6 8; do
                        run "$sigma" "$range" "$eta" "$fp" "$threshold" 1 6
                    done
                done
            done
        done
    done
    ;;
screen8)
    # Round 7's best had false positives 0.2 and threshold 0.25, σ 2.5: beyond those edges again.
    for fp in 0.2 0.3; do
        for threshold in 0.2 0.25; do
            for eta in 0.9 1; do
                for sigma in 2.5 3; do
                    run "$sigma" 6 "$eta" "$fp" "$threshold" 1 8
                done
            done
        done
    done
    ;;
screen10)
    # Round 9's best sat on the edges σ 3, false positives 0.3, range 6 of the earlier grids.
    for fp in 0.3 0.4; do
        for threshold in 0.25 0.3; do
            for sigma in 3 4; do
                for range in 6 8; do
                    run "$sigma" "$range" 0.9 "$fp" "$threshold" 1 10
                done
            done
        done
    done
    ;;
confirm)
    # confirm FROM TO N: the best N seed-1 candidates of round FROM on seeds 2 and 3, as round TO.
    awk -F, -v r="$2" '$12 == r' "$CSV" | sort -t, -k11,11g | head -"$4" |
        while IFS=, read -r sigma range eta fp threshold _; do
            for seed in 2 3; do
                run "$sigma" "$range" "$eta" "$fp" "$threshold" "$seed" "$3"
            done
        done
    ;;
best)
    awk -F, 'NR > 1 {
            key = $1 "," $2 "," $3 "," $4 "," $5
            if (!((key, $6) in seen)) { seen[key, $6] = 1; n[key]++; s[key] += $11
                for (d = 7; d <= 10; d++) acc[key, d] += $d }
        }
        END { for (key in n) if (n[key] >= 3)
            printf "%.4f %s %.3f/%.3f/%.3f/%.3f\n", s[key] / n[key], key,
                acc[key, 7] / n[key], acc[key, 8] / n[key], acc[key, 9] / n[key], acc[key, 10] / n[key] }
    ' "$CSV" | sort -g | head -"${2:-20}"
    ;;
*)
    echo "usage: $0 screen4 | screen6 | screen8 | screen10 | confirm FROM TO N | best [N]" >&2
    exit 2
    ;;
esac
