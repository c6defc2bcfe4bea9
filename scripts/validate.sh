#!/usr/bin/env bash
# make validate: the validation runs of docs/validation.md (single capsules,
# coupling issue items 1-4; pairs, issue #20 item 4), then their report and figures.
#
#   scripts/validate.sh [GROUP ...]    groups: sphere sphere_fine fig8 ib_order ib_lambda pairs rbc_fine pairs_fine
#                                      (default: all but rbc_fine and pairs_fine)
#   VALIDATE_FULL=1 scripts/validate.sh fig8    adds the 128^3 / 20480 resolution (~1 h on 2 cores)
#   VALIDATE_FULL=2 scripts/validate.sh fig8    and 192^3 / 32768 (~2.8 h of one core per correction)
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
[[ ${#groups[@]} -eq 0 ]] && groups=(sphere sphere_fine fig8 ib_order ib_lambda pairs)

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

# The pair group: streamlines round one capsule (Figs. 13, 16), red-cell pair
# trajectories (Fig. 15), and the bifurcation points y0c (Figs. 14, 17), one
# thread per run (THREADS is for the single runs).
pair_figures() {
  local fig=docs/figures py=/usr/bin/python3
  # Fig. 13: a sphere of the pair (G = 0.2, bending 0.01, 1280 elements, h = a/4, Re = 0.001) alone,
  # tank-treading at the centre of a channel 5a and 30a high; the fluid's shear plane at t = 10.
  local sphere=(--set "capsule[0].G=0.2" --set capsule[0].bending=0.01 --set capsule[0].level=3 --set flow.Re=0.001
                --set time.t_end=10.0 --set output.every=40)
  run streamlines_sphere_Ly5 examples/single_sphere.toml "${sphere[@]}" --set "domain.size=[20.0,5.0,10.0]" \
    --set "grid.cells=[80,20,40]" --set time.dt=0.0125 --set output.fields_every=800 --set output.membranes_every=800
  run streamlines_sphere_Ly30 examples/single_sphere.toml "${sphere[@]}" --set "domain.size=[20.0,30.0,10.0]" \
    --set "grid.cells=[80,120,40]" --set time.dt=0.004 --set output.fields_every=2500 --set output.membranes_every=2500
  # Fig. 16: one tumbling red cell of the pair (biconcave, Skalak, G = 0.05) at Ly = 10a, snapshots every unit of time.
  run streamlines_rbc_Ly10 examples/rbc_swinging.toml --set "capsule[0].G=0.05" --set capsule[0].viscosity_ratio=1.0 \
    --set flow.Re=0.001 --set "domain.size=[20.0,10.0,10.0]" --set "grid.cells=[80,40,40]" --set time.dt=0.0125 \
    --set time.t_end=8.0 --set output.every=40 --set output.fields_every=80 --set output.membranes_every=80
  for n in Ly5 Ly30; do
    [[ -d "$ROOT/streamlines_sphere_$n/fields" ]] && $py tools/plot_streamlines.py "$ROOT/streamlines_sphere_$n" \
      --frame capsule --out "$fig/pair_streamlines_sphere_$n.png"
  done
  for step in 480 560; do  # t = 6 and 7 at dt = 0.0125
    [[ -d "$ROOT/streamlines_rbc_Ly10/fields" ]] && $py tools/plot_streamlines.py "$ROOT/streamlines_rbc_Ly10" \
      --step $step --frame capsule --out "$fig/pair_streamlines_rbc_step$step.png"
  done
  # Fig. 15: two tumbling red cells (examples/pair_rbc.toml, G = 0.05, Ly = 10a) from several offsets y0.
  local dirs=()
  for y in 0.2 0.3 0.34 0.36 0.38 0.4 0.45 0.5; do
    run "pair_rbc_y0_$y" examples/pair_rbc.toml --set "capsule[0].center=[-5.0,$y,0.0]" \
      --set "capsule[1].center=[5.0,-$y,0.0]" --set time.dt=0.0125 --set time.max_volume_change=0.1
    dirs+=("$ROOT/pair_rbc_y0_$y")
  done
  $py tools/plot_trajectories.py -o "$fig/pair_trajectories_rbc_Ly10.png" "${dirs[@]}" || true
  # Fig. 18: the pair just above the reversing range, where the shift jumps, with a membrane snapshot
  # every shear time (dt = 0.0125: every 80 steps) through the encounter.
  run pair_rbc_collision examples/pair_rbc.toml --set "capsule[0].center=[-5.0,0.36,0.0]" \
    --set "capsule[1].center=[5.0,-0.36,0.0]" --set time.dt=0.0125 --set time.max_volume_change=0.1 \
    --set time.t_end=30.0 --set output.membranes_every=80
  [[ -d "$ROOT/pair_rbc_collision/capsules" ]] && $py tools/plot_shapes.py "$ROOT/pair_rbc_collision" \
    --step 1040 --step 1200 --step 1360 --step 1440 --step 1520 --step 1680 --out "$fig/pair_rbc_collision.png"
  # Figs. 14 and 17: y0c against Ly (resumable campaigns of their own; docs/campaigns.md).
  for c in pair_bifurcation_fig14 pair_bifurcation_rbc; do
    "$EXE" bifurcate "examples/$c.toml" --out "$ROOT/$c" > "$ROOT/$c.stdout" 2>&1 || echo "validate: $c did not converge everywhere (see $ROOT/$c/bifurcation.csv)"
    $py tools/plot_bifurcation.py "$ROOT/$c/bifurcation.csv" -o "$fig/$c.png" || true
  done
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
      [[ "${VALIDATE_FULL:-0}" -ge 1 ]] && res+=("128 icosahedron 5")
      [[ "${VALIDATE_FULL:-0}" -ge 2 ]] && res+=("192 octahedron 6")  # the paper's finest, 32768 elements
      for r in "${res[@]}"; do
        read -r n base level <<< "$r"
        # The step of every resolution is the advective limit 0.25 h / 5; at 192^3 the bending limit
        # h^3 / kappa_B (1.41e-3) binds first and would nearly double the steps, but it is
        # conservative by 2-3.5x (docs/coupling.md, "The time step"), so 192^3 takes the advective one too.
        step=(); [[ $n == 192 ]] && step=(--set time.dt=0.0026041666666666665)
        run "fig8_$n" - --set "capsule[0].viscosity_ratio=2.0" --set flow.Re=0.01 --set time.t_end=5.0 \
          --set "grid.cells=[$n,$n,$n]" --set "capsule[0].base=$base" --set "capsule[0].level=$level" --set output.every=8 \
          "${step[@]}"
        for v in ${FIG8_CORRECTIONS:-}; do  # e.g. FIG8_CORRECTIONS="smoothing full" (docs/validation.md §2)
          run "fig8_${v}_$n" - --set "capsule[0].viscosity_ratio=2.0" --set flow.Re=0.01 --set time.t_end=5.0 \
            --set "grid.cells=[$n,$n,$n]" --set "capsule[0].base=$base" --set "capsule[0].level=$level" --set output.every=8 \
            --set "ib.velocity_correction=\"$v\"" "${step[@]}"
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
    pairs)  # issue #20 item 4: the paper's Figs. 13-18 at h = a/4 (docs/pairs.md), about 1 h on 2 idle cores
      pair_figures ;;
    rbc_fine)  # issue #20 item 3: Fig. 11's two cases at h = a/6 and 5120 elements (~40 and ~60 min of one core)
      for c in "0.2 2.0 80.0" "1.4 7.0 40.0"; do
        read -r G lam tend <<< "$c"
        run "rbc_fine_G${G}_lambda$lam" examples/rbc_swinging.toml --set "capsule[0].G=$G" \
          --set "capsule[0].viscosity_ratio=$lam" --set "time.t_end=$tend" --set "grid.cells=[60,48,48]" \
          --set capsule[0].level=4 --set output.every=30 --set output.membranes_every=600
      done ;;
    pairs_fine)  # issue #20 item 4: pair outcomes near the thresholds again at h = a/6 and 5120 elements (~10 min each), and Fig. 17
      fine=(--set "grid.cells=[120,60,60]" --set capsule[0].level=4 --set capsule[1].level=4 --set time.dt=0.008
            --set time.max_volume_change=0.1)
      for y in 0.3 0.34 0.36 0.4; do  # red cells, G = 0.05: the rotation the paper has at 0.3, the jump at 0.36
        run "pair_fine_rbc_y0_$y" examples/pair_rbc.toml "${fine[@]}" \
          --set "capsule[0].center=[-5.0,$y,0.0]" --set "capsule[1].center=[5.0,-$y,0.0]"
      done
      for y in 0.25 0.29; do  # spheres, G = 0.2, Ly = 10a: reversing / crossing either side of y0c = 0.27 at h = a/4
        run "pair_fine_sphere_y0_$y" examples/pair_spheres.toml "${fine[@]}" \
          --set "capsule[0].center=[-5.0,$y,0.0]" --set "capsule[1].center=[5.0,-$y,0.0]"
      done
      # Fig. 17 at h = a/6: y0c of the red cells per G and Ly (36 runs, about 6 h of one core; resumable).
      c=pair_bifurcation_rbc_fine
      "$EXE" bifurcate "examples/$c.toml" --out "$ROOT/$c" > "$ROOT/$c.stdout" 2>&1 || echo "validate: $c did not converge everywhere (see $ROOT/$c/bifurcation.csv)"
      /usr/bin/python3 tools/plot_bifurcation.py "$ROOT/$c/bifurcation.csv" -o "docs/figures/$c.png" || true ;;
    *) echo "validate: unknown group '$g' (sphere, sphere_fine, fig8, ib_order, ib_lambda, pairs, rbc_fine, pairs_fine)" >&2; exit 2 ;;
  esac
done

/usr/bin/python3 tools/validation_report.py "$ROOT" --figures docs/figures > "$ROOT/report.md"
if compgen -G "$ROOT/ib_*_G*" > /dev/null; then  # the ib_order group's table and figure
  /usr/bin/python3 tools/ib_order_report.py "$ROOT" --figure docs/figures/validation_ib_order.png >> "$ROOT/report.md"
fi
echo "validate: report in $ROOT/report.md, figures in docs/figures/validation_*.png"
