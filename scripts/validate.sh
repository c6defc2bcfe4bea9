#!/usr/bin/env bash
# make validate: the single-capsule validation runs of docs/validation.md
# (coupling issue, items 1-4), then their report and figures.
#
#   scripts/validate.sh [GROUP ...]    groups: sphere sphere_fine fig8 ib_order ib_lambda (default: all five)
#   VALIDATE_FULL=1 scripts/validate.sh fig8    adds the 128^3 / 20480 resolution (~1 h on 2 cores)
#   FIG8_CORRECTIONS="smoothing full" scripts/validate.sh fig8   also with the velocity corrections
#   THREADS=2 (default: nproc), ROOT=runs/validate (default)
#
# Resumable: a case whose summary.json says "finished" is not rerun; a case
# that was interrupted continues from its newest checkpoint (capsflow resume;
# checkpoints every 10 wall-clock minutes), or is rerun from scratch when it has
# none (delete its directory to force a rerun).
# Results: ROOT/report.md (tables) and docs/figures/validation_*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
EXE=${EXE:-build/release/apps/capsflow/capsflow}
ROOT=${ROOT:-runs/validate}
THREADS=${THREADS:-$(nproc)}
mkdir -p "$ROOT"
groups=("$@")
[[ ${#groups[@]} -eq 0 ]] && groups=(sphere sphere_fine fig8 ib_order ib_lambda)

# run NAME CONFIG [--set k=v ...]
run() {
  local name=$1 config=$2
  shift 2
  local dir="$ROOT/$name"
  if [[ -f "$dir/summary.json" ]] && grep -q '"status": "finished"' "$dir/summary.json"; then
    echo "validate: $name finished earlier, kept"
    return
  fi
  if compgen -G "$dir/checkpoint/*.h5" > /dev/null; then
    echo "validate: resuming $name from its newest checkpoint"
    "$EXE" resume "$dir" --threads "$THREADS" >> "$ROOT/$name.stdout" 2>&1 || echo "validate: $name FAILED (see $dir/log.txt)"
    return
  fi
  echo "validate: running $name"
  local args=(run --out "$dir" --force --threads "$THREADS")
  [[ "$config" != "-" ]] && args+=("$config")
  "$EXE" "${args[@]}" "$@" --set checkpoint.minutes=10 > "$ROOT/$name.stdout" 2>&1 || echo "validate: $name FAILED (see $dir/log.txt)"
}

for g in "${groups[@]}"; do
  case $g in
    sphere)  # item 1 and 3: NH sphere, lambda = 1, no bending, G sweep (Fig. 9), 64^3 / 5120
      for G in 0.0125 0.025 0.05 0.1 0.2; do
        run "sphere_G$G" examples/single_sphere.toml --set "capsule[0].G=$G" --set time.t_end=16 --set output.every=16
      done ;;
    sphere_fine)  # item 1 at the next resolution, 96^3 / 8192
      for G in 0.0125 0.05 0.1; do
        run "sphere_fine_G$G" examples/single_sphere.toml --set "capsule[0].G=$G" --set time.t_end=10 \
          --set "grid.cells=[96,96,96]" --set capsule[0].base=octahedron --set capsule[0].level=5 --set output.every=16
      done ;;
    fig8)  # item 2: the paper's Fig. 8 case (lambda = 2, G = 0.1, bending 0.01, Re = 0.01) at several resolutions
      res=("32 icosahedron 3" "48 octahedron 4" "64 icosahedron 4" "96 octahedron 5")
      [[ "${VALIDATE_FULL:-0}" == "1" ]] && res+=("128 icosahedron 5")
      for r in "${res[@]}"; do
        read -r n base level <<< "$r"
        run "fig8_$n" - --set "capsule[0].viscosity_ratio=2.0" --set flow.Re=0.01 --set time.t_end=5.0 \
          --set "grid.cells=[$n,$n,$n]" --set "capsule[0].base=$base" --set "capsule[0].level=$level" --set output.every=8
        for v in ${FIG8_CORRECTIONS:-}; do  # e.g. FIG8_CORRECTIONS="smoothing full" (docs/validation.md §2)
          run "fig8_${v}_$n" - --set "capsule[0].viscosity_ratio=2.0" --set flow.Re=0.01 --set time.t_end=5.0 \
            --set "grid.cells=[$n,$n,$n]" --set "capsule[0].base=$base" --set "capsule[0].level=$level" --set output.every=8 \
            --set "ib.velocity_correction=\"$v\""
        done
      done ;;
    ib_order)  # issue #20: the order of the steady D in h, per velocity correction, 32^3 - 96^3 / 5120
      for v in none smoothing full; do
        for G in 0.0125 0.025 0.05 0.1; do
          sizes="32 48 64 96"
          [[ "$G" == "0.025" ]] && sizes+=" 128"  # one G to 128^3: the order from the three finest
          for n in $sizes; do
            run "ib_${v}_G${G}_$n" examples/single_sphere.toml --set "capsule[0].G=$G" --set time.t_end=6 \
              --set "grid.cells=[$n,$n,$n]" --set "ib.velocity_correction=\"$v\"" --set output.every=16
          done
        done
      done ;;
    ib_lambda)  # issue #20: the velocity corrections at a viscosity contrast, lambda = 5, D(t = 1) in an 8a box
      for v in none smoothing full; do
        for n in 32 48 64 96; do
          run "ibl_${v}_$n" - --set "domain.size=[8.0,8.0,8.0]" --set "grid.cells=[$n,$n,$n]" --set capsule[0].level=4 \
            --set time.t_end=1.0 --set capsule[0].viscosity_ratio=5.0 --set "ib.velocity_correction=\"$v\""
        done
      done ;;
    *) echo "validate: unknown group '$g' (sphere, sphere_fine, fig8, ib_order, ib_lambda)" >&2; exit 2 ;;
  esac
done

/usr/bin/python3 tools/validation_report.py "$ROOT" --figures docs/figures > "$ROOT/report.md"
if compgen -G "$ROOT/ib_*_G*" > /dev/null; then  # the ib_order group's table and figure
  /usr/bin/python3 tools/ib_order_report.py "$ROOT" --figure docs/figures/validation_ib_order.png >> "$ROOT/report.md"
fi
echo "validate: report in $ROOT/report.md, figures in docs/figures/validation_*.png"
