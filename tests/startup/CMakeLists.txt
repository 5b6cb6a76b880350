# Open MPI's start-up without mpiexec (src/app/app.cpp, prepare_singleton_mpi): a run started
# alone (a singleton) sets OMPI_MCA_pml=ob1 and OMPI_MCA_ess_singleton_isolated=1 where the user
# set neither (MPI_Init 0.3 s -> 0.02 s here); under mpiexec it sets nothing. summary.json's
# "mpi_startup" says which it set (check_startup.py). The tests check what was set and that the
# runs work, never how long they take. A few seconds in all.
set(SU_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_STARTUP ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_startup.py)
set(SU ARGS ${PROJECT_SOURCE_DIR}/examples/plate_simply_supported.yaml -mesh_size 0.2
        LABELS startup TIMEOUT 60 REJECT "PETSC ERROR|[Cc]ore dumped|Segmentation")
# What the runs must not inherit from whoever starts ctest: the two variables (a value of the
# user's is a test below), and as root the permission that mpiexec needs and a singleton does not.
set(SU_ALONE "OMPI_MCA_pml=unset:" "OMPI_MCA_ess_singleton_isolated=unset:"
             "OMPI_ALLOW_RUN_AS_ROOT=unset:" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=unset:")
set(BOTH OMPI_MCA_pml=ob1 OMPI_MCA_ess_singleton_isolated=1)

# Alone: both set (and as root it runs without OMPI_ALLOW_RUN_AS_ROOT).
thinshell_test(startup_singleton ${SU} OUTPUT ${SU_RUN}/singleton
  PROPERTIES ENVIRONMENT_MODIFICATION "${SU_ALONE}"
  CHECK startup ${CHECK_STARTUP} ${SU_RUN}/singleton --singleton --set ${BOTH})
# Under mpiexec on 1 and 2 ranks: nothing set.
foreach(np 1 2)
  thinshell_test(startup_mpiexec_np${np} NP ${np} ${SU} OUTPUT ${SU_RUN}/mpiexec_np${np}
    PROPERTIES ENVIRONMENT_MODIFICATION "OMPI_MCA_pml=unset:;OMPI_MCA_ess_singleton_isolated=unset:"
    CHECK startup ${CHECK_STARTUP} ${SU_RUN}/mpiexec_np${np} --launched)
endforeach()
# The user's OMPI_MCA_pml wins: thinshell sets only the other variable ...
thinshell_test(startup_user_pml ${SU} OUTPUT ${SU_RUN}/user_pml
  PROPERTIES ENVIRONMENT_MODIFICATION "${SU_ALONE};OMPI_MCA_pml=set:ob1"
  CHECK startup ${CHECK_STARTUP} ${SU_RUN}/user_pml --singleton
                --set OMPI_MCA_ess_singleton_isolated=1)
# ... and it is the value Open MPI uses: a messaging layer that does not exist stops MPI_Init,
# naming it (with thinshell's ob1 in its place the run would succeed). Nothing is written.
thinshell_test(startup_user_pml_in_effect ${SU} OUTPUT ${SU_RUN}/user_pml_bogus
  EXIT_CODE 1 MATCH "bogus" OUTPUT_AFTER EMPTY
  PROPERTIES ENVIRONMENT_MODIFICATION "${SU_ALONE};OMPI_MCA_pml=set:bogus")
# The user's OMPI_MCA_ess_singleton_isolated wins too (0: the singleton forks its orted).
thinshell_test(startup_user_isolated ${SU} OUTPUT ${SU_RUN}/user_isolated
  PROPERTIES ENVIRONMENT_MODIFICATION "${SU_ALONE};OMPI_MCA_ess_singleton_isolated=set:0"
  CHECK startup ${CHECK_STARTUP} ${SU_RUN}/user_isolated --singleton --set OMPI_MCA_pml=ob1)

# The checker fails on a summary with one error each.
thinshell_test(startup_checker_detects_errors COMMAND ${CHECK_STARTUP} --self-test
               LABELS startup TIMEOUT 60)
