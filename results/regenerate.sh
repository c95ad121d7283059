#!/usr/bin/env bash
# Regenerates every committed result folder from the shipped configs.
# Run from the repository root: results/regenerate.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release
hp=target/release/hpopt
$hp sweep configs/five_link.toml --compare
$hp sweep configs/double_wishbone.toml
$hp sweep configs/macpherson.toml
$hp sweep configs/trailing_arm.toml
$hp sweep configs/semi_trailing.toml
$hp sweep configs/semi_trailing_driven.toml
$hp sweep configs/three_link_irs.toml
$hp sweep configs/fsae_front.toml
$hp sweep configs/fsae_front_arb.toml
$hp sweep configs/fsae_front_tbar.toml
$hp sweep configs/fsae_axle_right.toml
for g in five_link double_wishbone macpherson fsae_front fsae_axle_right; do
  $hp roll configs/$g.toml
done
$hp sensitivity configs/five_link.toml
$hp run configs/a5_b5_relocation.toml
$hp relocate configs/a5_b5_relocation.toml --move A5.z=+5 --move B5.z=-5
$hp relocate configs/fsae_front.toml --adjust "pullrod=+2.0" --adjust "tie rod=-0.5" --out results/fsae_front_adjusted
$hp run configs/min_camber.toml
$hp run configs/dw_bump_steer.toml
$hp run configs/macpherson_camber.toml
$hp run configs/dw_min_camber.toml
$hp run configs/pareto.toml
$hp run configs/packaging.toml
$hp run configs/robust_camber.toml
$hp run configs/fsae_motion_ratio.toml
$hp run configs/fsae_ackermann.toml
$hp run configs/fsae_setup.toml
$hp study configs/bound_study.toml
$hp tolerance configs/five_link.toml --tolerances configs/tolerances.toml
$hp sweep configs/hmmwv_front.toml
$hp kc configs/hmmwv_kc.toml
$hp kc configs/fsae_kc.toml
$hp kc configs/fsae_arb_kc.toml
$hp kc configs/macpherson_kc.toml
$hp run configs/hmmwv_kc_study.toml
$hp run configs/hmmwv_lateral_toe.toml
$hp study configs/hmmwv_kc_bound_study.toml
# sensitivity.csv is large and regenerated on demand, not committed.
rm -f results/five_link_sensitivity/sensitivity.csv
