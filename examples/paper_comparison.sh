#!/bin/sh
# Regenerates docs/paper-comparison.md: runs the paper's study (Sect. 4.1, Figs. 12-13,
# Table 3) with the shipped sweep files and writes the comparison. On the texture-following
# grid of 48 nodes per wavelength (2026-12-24, 2 cores, on a day the machine ran 1.6-1.9x
# slower than the day before) Table 3 took 54 s, Fig. 13 59 s and Fig. 12 13.7 min (its
# short wavelengths need up to 5,888 nodes; a sweep that is stopped leaves the report
# saying Fig. 12 was not regenerated).
# Usage: sh examples/paper_comparison.sh [OUT_DIR]   (default out/paper-study)
set -e
OUT=${1:-out/paper-study}
cargo build --release
CIMT=target/release/cimt
mkdir -p "$OUT"
# The sweeps exit 1 when a point does not converge; the rows say so and the report shows it.
$CIMT sweep problems/sweeps/table3-damping.toml -o "$OUT/table3" --quiet || true
$CIMT sweep problems/sweeps/fig13-rq-torque.toml -o "$OUT/fig13" --quiet || true
$CIMT sweep problems/sweeps/fig12-wavelength.toml -o "$OUT/fig12" --quiet || true
# The shipped plans (on 2 cores, the same day: paper-question 6.0 min, paper-dimples 4.4 min,
# the latter with mass-conserving cavitation, the strip default for dimples).
$CIMT optimize problems/plans/paper-question.toml -o "$OUT/paper-question" --no-progress || true
$CIMT optimize problems/plans/paper-dimples.toml -o "$OUT/paper-dimples" --no-progress || true
python3 examples/paper_comparison.py "$OUT" docs/paper-comparison.md
