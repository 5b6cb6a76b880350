# Output tests: ResultWriter and probes on 1 and 2 ranks, then tools/check_output.py reads the
# folders back through solution.xdmf with h5py and compares the 1- and 2-rank results.
add_executable(test_io test_io.cpp)
target_link_libraries(test_io PRIVATE thinshell GTest::gtest)
target_compile_definitions(test_io PRIVATE THINSHELL_SOURCE_DIR="${THINSHELL_SOURCE_DIR}")

set(IO_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
foreach(np 1 2)
  thinshell_test(io_np${np} NP ${np} PROGRAM $<TARGET_FILE:test_io> ARGS -io_out ${IO_OUT}/np${np}
                 LABELS io mpi TIMEOUT 300 FIXTURE io_np${np})
endforeach()

if(THINSHELL_PYTHON)
  set(CHECK ${THINSHELL_PYTHON} ${THINSHELL_SOURCE_DIR}/tools/check_output.py)
  foreach(np 1 2)
    thinshell_test(io_check_xdmf_np${np} COMMAND ${CHECK} ${IO_OUT}/np${np}
                   LABELS io TIMEOUT 120 REQUIRES io_np${np})
  endforeach()
  thinshell_test(io_check_rest_geometry COMMAND ${CHECK} ${IO_OUT}/np2_rest
                 LABELS io TIMEOUT 120 REQUIRES io_np2)
  thinshell_test(io_ranks_agree COMMAND ${CHECK} ${IO_OUT}/np1 --compare ${IO_OUT}/np2 --rtol 1e-15
                 LABELS io TIMEOUT 120 REQUIRES io_np1 io_np2)
  # The checker itself: broken copies of a good folder must be rejected.
  thinshell_test(io_check_detects_errors
                 COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_detects_errors.py
                         ${THINSHELL_SOURCE_DIR}/tools/check_output.py ${IO_OUT}/np1 ${IO_OUT}
                 LABELS io TIMEOUT 300 REQUIRES io_np1)
else()
  message(WARNING "No python with h5py and numpy (apt-get install python3-h5py): the "
                  "io_check_xdmf and io_ranks_agree tests are not registered")
endif()

# ParaView itself, where it is installed (apt-get install paraview python3-paraview): its XDMF
# reader must read the files and see the arrays of solution.h5.
find_program(THINSHELL_PVBATCH pvbatch)
if(THINSHELL_PVBATCH)
  foreach(folder np2 np2_rest)
    thinshell_test(io_paraview_${folder}
                   COMMAND ${THINSHELL_PVBATCH} --force-offscreen-rendering
                           ${CMAKE_CURRENT_SOURCE_DIR}/paraview_check.py ${IO_OUT}/${folder}
                   LABELS io TIMEOUT 120 REQUIRES io_np2)
  endforeach()
endif()
