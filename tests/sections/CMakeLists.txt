# Sections, laminates, temperature and junctions (issue 24; docs/guide/sections.md): each case
# against a closed form or series computed in check_sections.py from the case's own numbers, on 1
# and 2 ranks, the two runs the same to 1e-8; and the bad inputs of sections, materials and
# junctions, each one line and exit 2 on 1 and 2 ranks.
set(SEC_CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(SEC_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_SEC ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/../solver/check_sections.py)
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)
set(CHECK_EQ ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/solver/check_equilibrium.py)
# The orthotropic ply of the plates: E1/E2 = 25, G12 = E2/2, nu12 = 0.25 (PLY_* t, angle).
set(UD 25e3:1e3:0.5e3:0.25)

# section_case(NAME [CASE FILE] [NO_EQUILIBRIUM] [WARNINGS...] [CHECK ...] [EQUILIBRIUM ARGS...]
#              [FLOORS FIELD=VALUE...]): NAME on 1 and 2 ranks (the case file cases/NAME.yaml, or
# FILE), each run's check (check_sections.py) with @DIR@ replaced by its folder, its equilibrium (reactions and loads
# balancing to 1e-8, with the loads a temperature is equivalent to; EQUILIBRIUM: more options of
# check_equilibrium.py; NO_EQUILIBRIUM: a buckling run, without reactions) and its output
# folder's consistency, and the two runs compared to 1e-8 (FLOORS: fields whose values are
# round-off, compared against the scale given).
function(section_case name)
  cmake_parse_arguments(S "NO_EQUILIBRIUM" "CASE" "WARNINGS;CHECK;EQUILIBRIUM;FLOORS" ${ARGN})
  set(floors "")
  foreach(f ${S_FLOORS})
    list(APPEND floors --floor ${f})
  endforeach()
  if(NOT S_CASE)
    set(S_CASE ${SEC_CASES}/${name}.yaml)
  endif()
  foreach(np 1 2)
    set(dir ${SEC_RUN}/${name}_np${np})
    string(REPLACE "@DIR@" "${dir}" check "${S_CHECK}")
    set(eq "")
    if(NOT S_NO_EQUILIBRIUM)
      set(eq CHECK equilibrium ${CHECK_EQ} ${dir} 1e-8 ${S_EQUILIBRIUM})
    endif()
    set(closed "")
    if(S_CHECK)
      set(closed CHECK closed_form ${CHECK_SEC} ${check})
    endif()
    thinshell_test(${name}_np${np} NP ${np} ARGS ${S_CASE} OUTPUT ${dir}
                   LABELS sections TIMEOUT 300 WARNINGS ${S_WARNINGS} CHECK_TIMEOUT 120
                   ${closed} ${eq} CHECK output ${CHECK_OUT} ${dir})
  endforeach()
  thinshell_test(${name}_ranks_agree
                 COMMAND ${CHECK_OUT} ${SEC_RUN}/${name}_np1 --compare ${SEC_RUN}/${name}_np2
                         --rtol 1e-8 ${floors}
                 LABELS sections TIMEOUT 120 REQUIRES ${name}_np1 ${name}_np2)
endfunction()

# Two sections: a stepped cantilever (nu = 0) against beam theory, within 0.5 %.
section_case(stepped_cantilever CHECK stepped @DIR@ 1e-4 10 5 1.2e6 1 0.2 0.1 0.005)
# Orthotropic and cross-ply simply supported squares against the Navier double series (their A,
# B, D against lamination theory first), within 1 % at h = 1/64 (1.9 %, 0.51 %, 0.13 % at 1/32,
# 1/64, 1/128 for the orthotropic square: second order).
section_case(ortho_plate CHECK navier @DIR@ plate ${UD}:0.01:0 1e-6 1 1 0.01)
section_case(crossply_plate
  CHECK navier @DIR@ plate ${UD}:0.0025:0/${UD}:0.005:90/${UD}:0.0025:0 1e-6 1 1 0.01)
# The angle-ply [45/-45/-45/45] against its converged reference (the case file says how it was
# found), within 1 %; its A, B, D against lamination theory.
foreach(np 1 2)
  thinshell_test(angleply_plate_np${np} NP ${np} ARGS ${SEC_CASES}/angleply_plate.yaml
                 OUTPUT ${SEC_RUN}/angleply_plate_np${np} LABELS sections TIMEOUT 300 WARNINGS
                 CHECK reference ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/solver/check_reference.py
                                 ${SEC_RUN}/angleply_plate_np${np} 0.01
                 CHECK clt ${CHECK_SEC} clt ${SEC_RUN}/angleply_plate_np${np} plate
                           ${UD}:0.0025:45/${UD}:0.0025:-45/${UD}:0.0025:-45/${UD}:0.0025:45)
endforeach()
thinshell_test(angleply_plate_ranks_agree
               COMMAND ${CHECK_OUT} ${SEC_RUN}/angleply_plate_np1
                       --compare ${SEC_RUN}/angleply_plate_np2 --rtol 1e-8
               LABELS sections TIMEOUT 120 REQUIRES angleply_plate_np1 angleply_plate_np2)
# Temperature: a bimetal strip's curvature (lamination theory, equal to Timoshenko's formula)
# within 0.5 %; a free plate curving by alpha dTg / t without a moment; a clamped one carrying
# E alpha dTg t^2 / (12 (1 - nu)).
section_case(bimetal_strip
  CHECK bimetal @DIR@ 1.4e5:1.4e5:7e4:0:0.04:0:1.2e-6:1.2e-6/1.0e5:1.0e5:5e4:0:0.06:0:1.9e-5:1.9e-5
        12 0.005 0.5)
# (The free plate's resultants and the clamped plate's displacement are round-off: compared
# against the moment E alpha dTg t^2 / (12 (1 - nu)) = 1.19e-5, its face stress 0.71, and the
# free plate's deflection 7.5e-4; the recovered fields take their cell fields' floors, and the
# error estimate of round-off resultants is round-off: against 1e-9, the estimate of a moment
# error of 1e-5 over the plate.)
set(THERMAL_FLOORS membrane_force=1e-3 moment=1.2e-5 stress_top=0.72 stress_bottom=0.72
                   von_mises_top=0.72 von_mises_bottom=0.72 error_estimate=1e-9)
section_case(thermal_free CHECK thermal_free @DIR@ 1e-5 1 0.01 1e-3 1e4 FLOORS ${THERMAL_FLOORS})
section_case(thermal_clamped CHECK thermal_clamped @DIR@ 1e4 0.3 1e-5 1 0.01 1e-3 2
             EQUILIBRIUM --groups left,right,bottom,top
             FLOORS displacement=7.5e-4 edge_rotation=1e-2 triangle_edge_rotation=1e-2
                    membrane_strain=1e-5 curvature_change=1e-2 energy=1e-9)
# Buckling of the orthotropic square in compression against the closed form, within 1 %.
section_case(ortho_buckling NO_EQUILIBRIUM CHECK buckling @DIR@ ${UD}:0.01:0 1 1 0.01)
# Junctions: the I-beam cantilever, and the same with its web off the flanges' middle: the tip
# deflection within 2 % of beam theory with the web's shear, the flange stress within 3 %.
section_case(i_beam CASE ${EX}/i_beam.yaml CHECK ibeam @DIR@ 0.1 10 2e7 0.3 0.5 0.4 0.03 0.02 0.02 0.03)
section_case(i_beam_offset CHECK ibeam @DIR@ 0.1 10 2e7 0.3 0.5 0.4 0.03 0.02 0.02 0.03)

# A clamp on a junction edge holds every sheet there; a free junction turns as one, each sheet
# keeping its angle to the others: three strips of a T (cases/t_joint.geo) against beam theory,
# within 0.5 % (+0.15 %, and +0.04 % / -0.003 % / 0.0 % at h = 1/16).
section_case(t_joint_clamped CHECK t_joint @DIR@ clamped 1e-4 1 1.2e6 0.25 0.02 5e-3)
section_case(t_joint_free CHECK t_joint @DIR@ free 1e-4 1 1.2e6 0.25 0.02 5e-3)

# -accuracy re-reads the sections on every refined mesh: the stepped cantilever from h = 0.5 on
# 2 ranks to 1e-3 against beam theory (check_sections.py value stepped 1e-4 10 5 1.2e6 1 0.2 0.1
# = 7.8125e-5), true error at most 1.5e-3 and the estimate within a factor 3 of it.
thinshell_test(accuracy_sections NP 2
               ARGS ${SEC_CASES}/stepped_cantilever.yaml -mesh_size 0.5 -accuracy 1e-3
                    -reference_probe tip -reference_component z -reference_value -7.8125e-5
                    -reference_source beam_theory
               OUTPUT ${SEC_RUN}/accuracy_sections LABELS sections accuracy TIMEOUT 300
               WORKDIR ${CMAKE_BINARY_DIR} MATCH "accuracy: mesh 3 "
               REJECT "PETSC ERROR|[Cc]ore dumped|Segmentation"
               CHECK check ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/accuracy/check_accuracy.py
                           ${SEC_RUN}/accuracy_sections 1e-3)

# Finite rotations under a temperature: a bimetal strip expanding along its length only curls
# into the circular arc of lamination theory's strain and curvature, within 0.1 % (2e-5 at the
# case's h = 1/8).
set(BIMETAL_ARC 1.4e5:1.4e5:7e4:0:0.04:0:1.2e-6:0/1.0e5:1.0e5:5e4:0:0.06:0:1.9e-5:0)
# (A free strip's resultants are round-off, compared against its thermal resultants N_T = 30,
# M_T = 0.52 and face stresses 6 M_T / t^2 = 310; its error estimate against 1e-6.)
set(BIMETAL_FLOORS membrane_force=30 moment=0.52 stress_top=310 stress_bottom=310
                   von_mises_top=310 von_mises_bottom=310 error_estimate=1e-6)
section_case(bimetal_arc CHECK bimetal_arc @DIR@ ${BIMETAL_ARC} 12 1e-3 250 FLOORS ${BIMETAL_FLOORS})

# The examples of sections, laminates, temperature and junctions (README), without warnings:
# the isotropic bimetal strip of examples/bimetal_strip.yaml also curls across its width (its
# plies expand both ways; a doubly curved strip), so its tip is within 2 % of the beam's arc
# (-1.4 % shortening, -0.6 % rise at h = 1/8); the cross-ply plate against the Navier series and
# its reference; the stiffened panel (no closed form) its equilibrium and the ranks' agreement.
section_case(example_bimetal_strip CASE ${EX}/bimetal_strip.yaml
  CHECK bimetal_arc @DIR@ 1.4e5:1.4e5:7e4:0:0.04:0:1.2e-6:1.2e-6/1.0e5:1.0e5:5e4:0:0.06:0:1.9e-5:1.9e-5
        12 0.02 250 FLOORS ${BIMETAL_FLOORS})
section_case(example_laminated_plate CASE ${EX}/laminated_plate.yaml
  CHECK navier @DIR@ plate
        140e9:10e9:5e9:0.3:1e-3:0/140e9:10e9:5e9:0.3:1e-3:90/140e9:10e9:5e9:0.3:1e-3:90/140e9:10e9:5e9:0.3:1e-3:0
        20 1 1 0.01)
section_case(example_stiffened_panel CASE ${EX}/stiffened_panel.yaml)

# Bad inputs: each one line from rank 0 naming what is wrong, exit 2, the output folder
# untouched, on 1 and 2 ranks (the good case of tests/bad_inputs, broken by options).
set(GOOD ${PROJECT_SOURCE_DIR}/tests/bad_inputs/cases/good.yaml)
set(STEEL -material_steel_E 2e11 -material_steel_nu 0.3)
set(UDM -material_ud_E1 25e3 -material_ud_E2 1e3 -material_ud_G12 500 -material_ud_nu12 0.25)
set(BAD_NOISE "PETSC ERROR|[Cc]ore dumped|WARNING! There are options you set|Segmentation")
set(ERROR "thinshell: error: [^\n]*")
function(section_bad name)
  cmake_parse_arguments(B "" "MATCH" "ARGS" ${ARGN})
  foreach(np 1 2)
    thinshell_test(bad_section_${name}_np${np} NP ${np} ARGS ${B_ARGS}
                   OUTPUT ${SEC_RUN}/bad_${name}_np${np} OUTPUT_AFTER EMPTY EXIT_CODE 2
                   MATCH "${ERROR}${B_MATCH}" REJECT "${BAD_NOISE}" COUNT_REGEX "thinshell: error:"
                   COUNT 1 LABELS sections bad_inputs TIMEOUT 60 WORKDIR ${CMAKE_BINARY_DIR})
  endforeach()
endfunction()
section_bad(two_sections
  ARGS ${SEC_CASES}/two_sections.yaml
  MATCH "triangle [0-9]+ .gmsh element tag. belongs to the groups 'one' and 'two', each with its own section")
section_bad(unknown_group ARGS ${GOOD} ${STEEL} -section_plat_thickness 0.01 -section_plat_material steel
  MATCH "option -section_plat_.: the mesh '[^']*square.geo' has no physical group 'plat'. its groups are: bottom, boundary")
section_bad(curve_group ARGS ${GOOD} ${STEEL} -section_left_thickness 0.01 -section_left_material steel
  MATCH "group 'left' of mesh '[^']*' is a curve. a section belongs to a physical surface")
section_bad(unknown_material ARGS ${GOOD} ${STEEL} -section_plate_thickness 0.01 -section_plate_material stel
  MATCH "option -section_plate_material: unknown material 'stel'. the materials are: steel")
section_bad(thickness ARGS ${GOOD} ${STEEL} -section_plate_thickness -1 -section_plate_material steel
  MATCH "option -section_plate_thickness: the thickness must be positive, got -1")
section_bad(no_thickness ARGS ${GOOD} ${STEEL} -section_plate_material steel
  MATCH "section 'plate' needs -section_plate_thickness")
section_bad(ortho_missing ARGS ${GOOD} -material_ud_E1 1 -material_ud_G12 1 -material_ud_nu12 0.2
        -section_plate_thickness 0.01 -section_plate_material ud
  MATCH "option -material_ud_E2 is missing: an orthotropic material needs E1, E2, G12 and nu12")
section_bad(mixed_keys ARGS ${GOOD} -material_ud_E 1 -material_ud_nu 0.3 -material_ud_E1 1
        -section_plate_thickness 0.01 -section_plate_material ud
  MATCH "material 'ud' mixes isotropic keys")
section_bad(no_alpha ARGS ${GOOD} ${STEEL} -section_plate_thickness 0.01 -section_plate_material steel
        -load_temperature 10
  MATCH "section 'plate' has a temperature change, but its material 'steel' has no thermal expansion .-material_steel_alpha.")
section_bad(default_no_alpha ARGS ${GOOD} -load_temperature_gradient 10
  MATCH "the default material, whose thermal expansion -material_alpha is not given")
section_bad(ply_count ARGS ${GOOD} ${UDM} -section_plate_plies ud,ud -section_plate_ply_thickness 0.01,0.01,0.01
  MATCH "option -section_plate_ply_thickness: 3 value.s. for 2 plies")
section_bad(layup_and_thickness ARGS ${GOOD} ${UDM} -section_plate_plies ud -section_plate_ply_thickness 0.01
        -section_plate_thickness 0.01
  MATCH "section 'plate' has both thickness/material and plies")
section_bad(orientation_normal ARGS ${GOOD} ${UDM} -section_plate_thickness 0.01 -section_plate_material ud
        -section_plate_orientation 0,0,1
  MATCH "option -section_plate_orientation: the direction .0, 0, 1. is .within 0.6 degrees. normal to triangle [0-9]+")
section_bad(hinge_laminate ARGS ${GOOD} ${UDM} -section_plate_thickness 0.01 -section_plate_material ud
        -model_bending hinge
  MATCH "section 'plate' .[^)]*. is anisotropic or laminated, and the hinge model has no anisotropic form: use -model_bending morley")
section_bad(hinge_gradient ARGS ${GOOD} -material_alpha 1e-5 -load_temperature_gradient 1 -model_bending hinge
  MATCH "temperature gradient through the thickness [^\n]*use -model_bending morley")
section_bad(hinge_junction ARGS ${EX}/i_beam.yaml -model_bending hinge
  MATCH "junction edge.s. .edges of three or more triangles., which the hinge model cannot join rigidly: use -model_bending morley")
section_bad(midedge_junction ARGS ${EX}/i_beam.yaml -model_bending midedge
  MATCH "junction edge.s. [^\n]*averaged mid-edge model cannot join rigidly: use -model_bending morley")
section_bad(symmetry_junction ARGS ${EX}/i_beam.yaml -bc_symmetry_y junctions
  MATCH "option -bc_symmetry_y: group 'junctions' runs along a junction edge .three or more sheets.")
