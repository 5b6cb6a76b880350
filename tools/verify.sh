#!/bin/sh
# The one command that reruns every verification study and regenerates docs/VERIFICATION.md
# (tables, CSVs and plots in docs/verification/). Runs in about 16 minutes on 2 cores (the
# three bending models hinge / midedge / morley side by side; morley, with one extra unknown
# per edge, takes about 2-3 times the hinge model's time on the same mesh, midedge about 1.4).
#   tools/verify.sh            # all studies, then the document
#   tools/verify.sh --doc-only # only regenerate the document from results/study/
# Needs build/thinshell (./run_tests.sh or cmake --build build) and Debian's python3
# (numpy, matplotlib). Study folders go to results/study/<label> (not committed).
set -e
cd "$(dirname "$0")/.."
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# Run a private copy of the executable, so that a rebuild of build/ during the studies (it
# relinks build/thinshell) cannot fail runs half-way; THINSHELL_EXE overrides build/thinshell.
EXE=${THINSHELL_EXE:-build/thinshell}
if [ "$1" != "--doc-only" ]; then
  for i in $(seq 60); do [ -x "$EXE" ] && break; sleep 2; done
  [ -x "$EXE" ] || { echo "verify.sh: $EXE is missing (build first: ./run_tests.sh)" >&2; exit 2; }
  TMPD=$(mktemp -d); trap 'rm -rf "$TMPD"' EXIT
  cp "$EXE" "$TMPD/thinshell"
fi
S="$PY tools/study.py --exe ${TMPD:-.}/thinshell"
OUT=results/study
SQ="0.0625,0.03125,0.015625,0.0078125"
# The bending-model variants; make_verification_doc.py looks these names up (hinge, or
# hinge_stvk where the membrane variants are also run; midedge; morley). Every variant names its
# model: the default (morley) is not what the hinge_* variants mean.
MM="--variant midedge:model_bending=midedge --variant morley:model_bending=morley"
H3="--variant hinge:model_bending=hinge $MM"
HS="--variant hinge_stvk:model_bending=hinge,model_membrane=stvk"
HL="--variant model_linear:model_bending=hinge,model_linear"
FAIL=0
run() { "$@" || FAIL=1; }   # a failed run is kept in its table as FAILED; go on with the rest

if [ "$1" != "--doc-only" ]; then
  rm -rf "$OUT"
  # Section 1 plates, unstructured (Frontal-Delaunay) meshes: the model variants.
  for c in plate_simply_supported plate_clamped; do
    run $S examples/$c.yaml --sizes $SQ --out $OUT/$c --label $c $HS \
      --variant hinge_linear_membrane:model_bending=hinge,model_membrane=linear $HL $MM
  done
  for c in plate_ss_point plate_clamped_point; do
    run $S examples/$c.yaml --sizes $SQ --out $OUT/$c --label $c $HS $HL $MM
  done
  # The disks at h = 1/128 are the largest runs: 180 000 unknowns (hinge, midedge), 360 000
  # (morley: estimated 1 minute and a few GB each).
  for c in disk_clamped disk_clamped_point; do
    run $S examples/$c.yaml --sizes 0.125,$SQ --out $OUT/$c --label $c $HS $HL $MM
  done
  # 2 ranks: the same answers, and what the second core buys.
  run $S examples/plate_clamped.yaml --sizes 0.015625,0.0078125,0.00390625 --ranks 2 \
    --out $OUT/plate_clamped_2ranks --label plate_clamped_2ranks \
    --variant hinge_stvk_np2:model_bending=hinge,model_membrane=stvk
  # Structured square (meshes/square_structured.geo, right triangles; n = 1/h per side).
  for c in plate_simply_supported plate_clamped; do
    for p in 0 1 2; do
      run $S examples/$c.yaml --sizes 0.0625,0.03125,0.015625,0.0078125 \
        --set mesh_file=meshes/square_structured.geo --geo-number "n=round(1/h);pattern=$p" \
        --out $OUT/${c}_structured_p$p --label ${c}_structured_p$p $H3
    done
  done
  # Sliver triangles along the left edge (meshes/square_sliver.geo).
  for c in plate_simply_supported plate_clamped; do
    run $S examples/$c.yaml --sizes 0.03125,0.015625,0.0078125 \
      --set mesh_file=meshes/square_sliver.geo --out $OUT/${c}_sliver --label ${c}_sliver \
      --variant hinge:model_bending=hinge --variant morley:model_bending=morley
  done
  # Section 2: linear shells (-model_linear as in the examples), the three bending models, with
  # the symmetry planes of the references (quarter, octant, quarter); the full roof checks the
  # quarter roof's symmetry planes.
  run $S examples/scordelis_lo.yaml --sizes 2,1,0.5,0.25 --out $OUT/scordelis_lo \
    --label scordelis_lo $H3
  run $S examples/scordelis_lo_full.yaml --sizes 2,1,0.5 --out $OUT/scordelis_lo_full \
    --label scordelis_lo_full $H3
  run $S examples/pinched_cylinder.yaml --sizes 20,10,5,2.5 --out $OUT/pinched_cylinder \
    --label pinched_cylinder $H3
  run $S examples/pinched_hemisphere.yaml --sizes 1,0.5,0.25 --out $OUT/pinched_hemisphere \
    --label pinched_hemisphere $H3
  # Section 3: large deflection (load steps as in the examples).
  run $S examples/cantilever_shear.yaml --sizes 0.5,0.25,0.125 --out $OUT/cantilever_shear \
    --label cantilever_shear $H3
  run $S examples/rollup.yaml --sizes 0.5,0.25,0.125 --out $OUT/rollup --label rollup \
    --variant hinge:model_bending=hinge --variant morley:model_bending=morley
  # The slowest study (20 load steps, about 13 Newton iterations each): morley about 25 s.
  run $S examples/slit_annulus.yaml --sizes 1,0.5 --out $OUT/slit_annulus --label slit_annulus \
    --variant hinge:model_bending=hinge --variant morley:model_bending=morley
  # Section 5: real structures (tests/sections): each reference computed from the case's numbers
  # by tests/solver/check_sections.py (beam theory, the Navier series, lamination theory); the
  # hinge model has no anisotropic form and no junctions, so morley (and midedge on the plates).
  CS="$PY tests/solver/check_sections.py value"
  SC=tests/sections/cases
  UD=25e3:1e3:0.5e3:0.25
  BI=1.4e5:1.4e5:7e4:0:0.04:0:1.2e-6:1.2e-6/1.0e5:1.0e5:5e4:0:0.06:0:1.9e-5:1.9e-5
  BA=1.4e5:1.4e5:7e4:0:0.04:0:1.2e-6:0/1.0e5:1.0e5:5e4:0:0.06:0:1.9e-5:0
  MO="--variant morley:model_bending=morley"
  run $S $SC/stepped_cantilever.yaml --sizes 0.5,0.25,0.125,0.0625 --probe tip --component z \
    --ref=-$($CS stepped 1e-4 10 5 1.2e6 1 0.2 0.1) --out $OUT/sections_stepped \
    --label sections_stepped $MO
  run $S $SC/ortho_plate.yaml --sizes $SQ --ref=$($CS navier $UD:0.01:0 1e-6 1 1) \
    --probe center --component z --out $OUT/sections_ortho --label sections_ortho $MM
  run $S $SC/crossply_plate.yaml --sizes $SQ \
    --ref=$($CS navier $UD:0.0025:0/$UD:0.005:90/$UD:0.0025:0 1e-6 1 1) --probe center \
    --component z --out $OUT/sections_crossply --label sections_crossply $MM
  run $S $SC/angleply_plate.yaml --sizes $SQ --out $OUT/sections_angleply \
    --label sections_angleply $MM
  run $S $SC/bimetal_strip.yaml --sizes 0.5,0.25,0.125,0.0625 --probe tip --component z \
    --ref=-$($CS bimetal $BI 12 0.5) --out $OUT/sections_bimetal --label sections_bimetal $MO
  run $S $SC/bimetal_arc.yaml --sizes 0.5,0.25,0.125,0.0625 --probe tip --component z \
    --ref=-$($CS bimetal_arc $BA 12 250) --out $OUT/sections_bimetal_arc \
    --label sections_bimetal_arc $MO
  run $S examples/i_beam.yaml --sizes 0.1,0.05,0.025 --probe tip --component z \
    --ref=-$($CS ibeam 0.1 10 2e7 0.3 0.5 0.4 0.03 0.02) --out $OUT/sections_i_beam \
    --label sections_i_beam $MO
  run $S $SC/i_beam_offset.yaml --sizes 0.1,0.05,0.025 --probe tip --component z \
    --ref=-$($CS ibeam 0.1 10 2e7 0.3 0.5 0.4 0.03 0.02) --out $OUT/sections_i_beam_offset \
    --label sections_i_beam_offset $MO
fi
$PY tools/make_verification_doc.py "$OUT" docs
exit $FAIL
