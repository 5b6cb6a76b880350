# Many ranks (issue 27, item 5): 1 and 8 ranks (oversubscribed on this 2-core machine) agree to
# 1e-8 on a nonlinear shell and on an arc-length path through two limit points, and the memory
# estimate holds per rank at 8 ranks (tests/ranks/check_ranks.py; docs/guide/testing.md). The
# 8-rank runs run alone (RUN_SERIAL); about 1 minute in all.
set(RANKS_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_RANKS ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_ranks.py)
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(RANKS_NOISE "PETSC ERROR|[Cc]ore dumped|Segmentation|WARNING! There are options you set")
set(RANKS LABELS mpi reliability TIMEOUT 300 REJECT "${RANKS_NOISE}")

# ranks_pair(NAME ARGS...): thinshell with ARGS on 1 rank (ranks_NAME_np1) and on 8
# (ranks_NAME_np8, alone, each rank's memory sampled by check_ranks.py run into
# runs/NAME_np8.memory.json), the 8-rank run's memory against its estimate (ranks_NAME_memory),
# and the two runs' output folders compared to 1e-8 by tools/check_output.py --compare
# (ranks_NAME_agree: mesh, load factors, displacements, edge rotations, every field, probes,
# energies).
function(ranks_pair name)
  set(dir ${RANKS_RUN}/${name})
  thinshell_test(ranks_${name}_np1 NP 1 ARGS ${ARGN} OUTPUT ${dir}_np1 ${RANKS}
                 FIXTURE ranks_${name}_np1)
  thinshell_test(ranks_${name}_np8
    COMMAND ${CHECK_RANKS} run --exe $<TARGET_FILE:thinshell_exe>
            --samples ${dir}_np8.memory.json --
            ${THINSHELL_MPIEXEC} -n 8 $<TARGET_FILE:thinshell_exe> ${ARGN} -output ${dir}_np8
    ${RANKS} FIXTURE ranks_${name}_np8 PROPERTIES RUN_SERIAL TRUE)
  thinshell_test(ranks_${name}_memory LABELS mpi reliability TIMEOUT 60
                 REQUIRES ranks_${name}_np8
                 COMMAND ${CHECK_RANKS} memory ${dir}_np8 ${dir}_np8.memory.json)
  thinshell_test(ranks_${name}_agree LABELS mpi reliability TIMEOUT 120
                 REQUIRES ranks_${name}_np1 ranks_${name}_np8
                 COMMAND ${CHECK_OUT} ${dir}_np1 --compare ${dir}_np8 --rtol 1e-8)
endfunction()

# The pinched hemisphere with its hole on the nonlinear model in 10 load steps (h = 0.5: 4791
# unknowns; measured: 7.6e-11 to 8.2e-11 the largest relative difference, 8 ranks 4-17 s).
ranks_pair(hemisphere ${EX}/pinched_hemisphere.yaml -model_linear false -load_steps 10
           -mesh_size 0.5)
# The hinged roof's arc-length path through both limit points (h = 16, 38 steps; measured:
# 3.8e-10 along the path, 8 ranks 25-45 s), and its limit loads (summary.json's events: the
# same steps, types and negative eigenvalue counts, load factors to 1e-8; measured 1e-14 to
# 1.3e-9 over 6 runs: a step near the limit point that ends one Newton iteration earlier at the
# residual's round-off floor, which the ranks' summation order moves).
ranks_pair(roof ${EX}/hinged_roof.yaml -mesh_size 16)
thinshell_test(ranks_roof_events LABELS mpi reliability TIMEOUT 60
               REQUIRES ranks_roof_np1 ranks_roof_np8
               COMMAND ${CHECK_RANKS} events ${RANKS_RUN}/roof_np1 ${RANKS_RUN}/roof_np8
                       --rtol 1e-8 --min-events 2)

# The memory estimate per rank where the direct factor is a good part of it: the simply
# supported plate at h = 1/64 (29081 unknowns) on 8 ranks (measured: the largest rank 0.71-0.82 of
# its share). (At 1.15e5 unknowns it does not hold: docs/guide/testing.md.)
thinshell_test(ranks_plate_np8
  COMMAND ${CHECK_RANKS} run --exe $<TARGET_FILE:thinshell_exe>
          --samples ${RANKS_RUN}/plate_np8.memory.json --
          ${THINSHELL_MPIEXEC} -n 8 $<TARGET_FILE:thinshell_exe>
          ${EX}/plate_simply_supported.yaml -mesh_size 0.015625 -output ${RANKS_RUN}/plate_np8
  ${RANKS} FIXTURE ranks_plate_np8 PROPERTIES RUN_SERIAL TRUE)
thinshell_test(ranks_plate_memory LABELS mpi reliability TIMEOUT 60 REQUIRES ranks_plate_np8
               COMMAND ${CHECK_RANKS} memory ${RANKS_RUN}/plate_np8
                       ${RANKS_RUN}/plate_np8.memory.json)

# The checkers fail on events and memory samples with one error each.
thinshell_test(ranks_checker_detects_errors COMMAND ${CHECK_RANKS} --self-test
               LABELS mpi reliability TIMEOUT 60)

# Parallel mesh input (docs/guide/parallel_input.md): the case's mesh converted once
# (-mesh_convert), then read in parallel on 3 ranks, the I-beam (junctions, sections, edge
# unknowns) partitioned by METIS (the gathered graph), Scordelis-Lo (a curved shell, the default
# model) by PT-Scotch in parallel; the results agree with the serial path on 1 rank to 1e-8
# (direct solves: round-off only).
set(PIN_PARTITION_i_beam metis)
set(PIN_PARTITION_scordelis_lo ptscotch)
foreach(case i_beam scordelis_lo)
  set(dir ${RANKS_RUN}/pin_${case})
  # The mesh file beside the runs folder (-mesh_convert writes a file, it makes no folder).
  set(pin ${CMAKE_CURRENT_BINARY_DIR}/pin_${case}.h5)
  thinshell_test(ranks_pin_${case}_convert NP 1 ARGS ${EX}/${case}.yaml -mesh_convert ${pin}
                 LABELS mpi reliability TIMEOUT 120 FIXTURE ranks_pin_${case}_convert
                 MATCH "wrote the mesh file [^ ]*pin_${case}.h5 .[0-9]+ vertices" REJECT "${RANKS_NOISE}")
  thinshell_test(ranks_pin_${case}_np1 NP 1 ARGS ${EX}/${case}.yaml OUTPUT ${dir}_np1 ${RANKS}
                 FIXTURE ranks_pin_${case}_np1)
  thinshell_test(ranks_pin_${case}_np3 NP 3 ARGS ${EX}/${case}.yaml -mesh_file ${pin}
                 -partition ${PIN_PARTITION_${case}} OUTPUT ${dir}_np3 ${RANKS} REQUIRES ranks_pin_${case}_convert
                 FIXTURE ranks_pin_${case}_np3)
  thinshell_test(ranks_pin_${case}_agree LABELS mpi reliability TIMEOUT 120
                 REQUIRES ranks_pin_${case}_np1 ranks_pin_${case}_np3
                 COMMAND ${CHECK_OUT} ${dir}_np1 --compare ${dir}_np3 --rtol 1e-8)
endforeach()
