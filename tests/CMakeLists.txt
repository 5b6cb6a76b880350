include(GoogleTest)

# mpiexec as root on a 2-core machine (Open MPI)
# For the tests only, never set for users (a cluster needs its own transport): pml ob1 starts a
# run on one machine 0.25 s sooner than the default transport selection, and
# odls_base_sigkill_timeout 0 stops mpiexec waiting 2 s (two 1 s kill timeouts) after a run that
# exits non-zero (every bad-input test) for processes that have already ended. The tests that
# signal mpiexec (SIGTERM, forwarded to the ranks, which then finish their step) use
# THINSHELL_MPIEXEC_SIGNALS: with no kill timeout mpiexec kills the ranks at once.
set(THINSHELL_MPIEXEC_SIGNALS ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
    --bind-to none --mca pml ob1)
set(THINSHELL_MPIEXEC ${THINSHELL_MPIEXEC_SIGNALS} --mca odls_base_sigkill_timeout 0)
set(THINSHELL_TEST_MESHES ${CMAKE_CURRENT_SOURCE_DIR}/meshes)
set(THINSHELL_SOURCE_DIR ${PROJECT_SOURCE_DIR})
# thinshell_test(): every test but the GoogleTest-discovered ones (tests/cmake/ThinshellTest.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/ThinshellTest.cmake)

# Kernel tests: pure functions, no MPI, no PETSc.
file(GLOB KERNEL_TEST_SOURCES CONFIGURE_DEPENDS kernels/*.cpp)
if(KERNEL_TEST_SOURCES)
  add_executable(test_kernels ${KERNEL_TEST_SOURCES})
  target_link_libraries(test_kernels PRIVATE thinshell_kernels GTest::gtest_main quadmath)
  gtest_discover_tests(test_kernels DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS kernels)
endif()

if(THINSHELL_KERNELS_ONLY)
  return()
endif()

# A python with h5py and numpy (Debian's python3-h5py is for /usr/bin/python3; a pyenv python
# first on PATH may lack it). Override with -DTHINSHELL_PYTHON=...
if(NOT THINSHELL_PYTHON)
  foreach(candidate /usr/bin/python3 python3)
    find_program(_ts_python NAMES ${candidate} NO_CACHE)
    if(_ts_python)
      execute_process(COMMAND ${_ts_python} -c "import h5py, numpy" RESULT_VARIABLE _ts_rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_ts_rc EQUAL 0)
        set(THINSHELL_PYTHON ${_ts_python} CACHE FILEPATH "Python with h5py and numpy")
        break()
      endif()
    endif()
    unset(_ts_python)
  endforeach()
endif()
if(NOT THINSHELL_PYTHON)
  message(FATAL_ERROR "the tests need a python3 with h5py and numpy (Debian: python3-h5py "
                      "python3-numpy; ./run.sh --deps-only installs them), or -DTHINSHELL_PYTHON=")
endif()

# Unit tests of the library (mesh reading, topology, checks) on one process.
file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
if(UNIT_TEST_SOURCES)
  add_executable(test_unit ${UNIT_TEST_SOURCES})
  target_link_libraries(test_unit PRIVATE thinshell GTest::gmock GTest::gtest_main)
  target_include_directories(test_unit PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_unit PRIVATE
    THINSHELL_TEST_MESHES="${THINSHELL_TEST_MESHES}"
    THINSHELL_SOURCE_DIR="${THINSHELL_SOURCE_DIR}")
  gtest_discover_tests(test_unit DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)
endif()

# MPI tests: one GoogleTest binary with a PETSc main, run on 1 and 2 ranks.
file(GLOB MPI_TEST_SOURCES CONFIGURE_DEPENDS mpi/*.cpp)
if(MPI_TEST_SOURCES)
  add_executable(test_mpi ${MPI_TEST_SOURCES})
  target_link_libraries(test_mpi PRIVATE thinshell GTest::gmock GTest::gtest)
  target_include_directories(test_mpi PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_mpi PRIVATE
    THINSHELL_TEST_MESHES="${THINSHELL_TEST_MESHES}"
    THINSHELL_SOURCE_DIR="${THINSHELL_SOURCE_DIR}")
  foreach(np 1 2)
    thinshell_test(mpi_np${np} NP ${np} PROGRAM $<TARGET_FILE:test_mpi> LABELS mpi TIMEOUT 600)
  endforeach()
  # Parallel mesh input on 3 ranks too: slices, parts and homes that do not line up.
  thinshell_test(mpi_parallel_input_np3 NP 3 PROGRAM $<TARGET_FILE:test_mpi>
                 ARGS --gtest_filter=*ParallelInput* LABELS mpi TIMEOUT 300)
endif()

# End-to-end tests of the executable (scripts under tests/e2e).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/CMakeLists.txt)
  add_subdirectory(e2e)
endif()

# Output tests (tests/io).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()

# Assembly and solver tests, and the examples as regression tests.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/solver/CMakeLists.txt)
  add_subdirectory(solver)
endif()

# Verification against published answers and stability at the extremes (tests/verification).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/verification/CMakeLists.txt)
  add_subdirectory(verification)
endif()

# Model advice (issue 12): the warnings, each triggered by a small case, and the clean cases.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/advice/CMakeLists.txt)
  add_subdirectory(advice)
endif()

# Reliability (issue 6): the corpus of bad inputs, failed solves, interrupted and restarted runs.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/CMakeLists.txt)
  add_subdirectory(bad_inputs)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reliability/CMakeLists.txt)
  add_subdirectory(reliability)
endif()

# Accuracy on demand (issue 13): -accuracy against the published answers (tests/accuracy).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/accuracy/CMakeLists.txt)
  add_subdirectory(accuracy)
endif()

# Stability (issue 10): limit points, arc-length, buckling, imperfections (tests/stability).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/stability/CMakeLists.txt)
  add_subdirectory(stability)
endif()

# Sections, laminates, temperature, junctions (issue 24; tests/sections).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sections/CMakeLists.txt)
  add_subdirectory(sections)
endif()

# Timing in summary.json, each phase counted once, for every analysis (issue 27; tests/timing).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/timing/CMakeLists.txt)
  add_subdirectory(timing)
endif()

# Many ranks: 1 and 8 ranks agree, the memory estimate per rank at 8 (issue 27; tests/ranks).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ranks/CMakeLists.txt)
  add_subdirectory(ranks)
endif()

# Open MPI's start-up of a run without mpiexec: what it sets, never under mpiexec (tests/startup).
add_subdirectory(startup)

# Recovered resultants and the error estimate (issue 25): tests/recovery.
add_subdirectory(recovery)

# The fuzz corpus (issue 27): mutated examples and meshes on 1 and 2 ranks (tests/fuzz).
add_subdirectory(fuzz)

# Documentation: the links of README.md and docs/, no references outside the repository.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/docs/CMakeLists.txt)
  add_subdirectory(docs)
endif()
