# The fuzz corpus (issue 27, "inputs no one meant to write"): make_corpus.py writes a few hundred
# mutations of the examples and meshes (seeded, the same on every run) into the build tree, and
# run_batch.py runs each batch on 1 and 2 ranks. Every run must end by itself within its time
# limit with exit 0, 1 or 2 (2 where the input is certainly wrong, 0 where it is valid), print
# at most one 'thinshell: error:' line and no PETSc traceback, and on exit 2 leave its output
# folder (a fresh one holding a sentinel file) as it was. fuzz_detects_failures shows that the driver fails on
# each kind of misbehaviour. The label takes 2 to 3 minutes with ctest -j2 on 2 cores
# (docs/guide/testing.md, "The fuzz corpus").

set(FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
set(FUZZ_WORK ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(FUZZ_BATCHES 24)
find_program(FUZZ_GMSH gmsh) # the corpus meshes meshes/*.geo with the gmsh program
if(NOT FUZZ_GMSH)
  message(STATUS "gmsh (the program) not found: no fuzz tests")
  return()
endif()
# For the tests only: ob1 starts faster, mpiexec need not wait a second before it kills what is
# left of a job whose rank exited non-zero, and a rank that waits for another yields its core
# (the batches run several small jobs at a time).
set(FUZZ_ENV OMPI_MCA_pml=ob1 OMPI_MCA_odls_base_sigkill_timeout=0 OMPI_MCA_mpi_yield_when_idle=1)
string(REPLACE ";" " " FUZZ_MPIEXEC "${THINSHELL_MPIEXEC}")

thinshell_test(fuzz_corpus
  COMMAND ${THINSHELL_PYTHON} ${FUZZ_DIR}/make_corpus.py --source ${PROJECT_SOURCE_DIR}
          --out ${FUZZ_CORPUS} --gmsh ${FUZZ_GMSH} --batches ${FUZZ_BATCHES}
  LABELS fuzz TIMEOUT 120 FIXTURE fuzz_corpus)

math(EXPR last "${FUZZ_BATCHES} - 1")
foreach(k RANGE ${last})
  if(k LESS 10)
    set(name fuzz_batch_0${k})
  else()
    set(name fuzz_batch_${k})
  endif()
  thinshell_test(${name} NP 2
    COMMAND ${THINSHELL_PYTHON} ${FUZZ_DIR}/run_batch.py --manifest ${FUZZ_CORPUS}/manifest.json
            --batch ${k} --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec ${FUZZ_MPIEXEC}
            --work ${FUZZ_WORK} --timeout 60 --jobs 3
    LABELS fuzz TIMEOUT 400 REQUIRES fuzz_corpus
    PROPERTIES ENVIRONMENT "${FUZZ_ENV}")
endforeach()

# The driver must be able to fail: a fake thinshell that crashes, hangs, prints two error lines,
# a traceback, writes on exit 2, ..., and the real one on an input marked wrong that it accepts.
thinshell_test(fuzz_detects_failures NP 2
  COMMAND ${THINSHELL_PYTHON} ${FUZZ_DIR}/check_driver.py --thinshell $<TARGET_FILE:thinshell_exe>
          --mpiexec ${FUZZ_MPIEXEC} --source ${PROJECT_SOURCE_DIR}
          --work ${CMAKE_CURRENT_BINARY_DIR}/driver_check
  LABELS fuzz TIMEOUT 120 PROPERTIES ENVIRONMENT "${FUZZ_ENV}")
