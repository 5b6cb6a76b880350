# Run thinshell on a bad input and check what it leaves behind.
#   cmake -DCMD=... -DEXIT_CODE=n -DMATCH=re [-DOUTDIR=dir] [-DALLOW_OUTPUT=1] ... -P run_bad.cmake
# The checks of ../e2e/expect.cmake (exit status, MATCH, REJECT, COUNT_REGEX), then, with OUTDIR
# (removed before the run): no temporary file in it, and unless ALLOW_OUTPUT, no file at all
# (errors found before the solve must not touch the output folder).
if(DEFINED OUTDIR)
  file(REMOVE_RECURSE "${OUTDIR}")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/../e2e/expect.cmake)
if(DEFINED OUTDIR)
  file(GLOB tmp "${OUTDIR}/*.tmp")
  if(tmp)
    message(FATAL_ERROR "temporary files left in ${OUTDIR}: ${tmp}")
  endif()
  file(GLOB any "${OUTDIR}/*")
  if(any AND NOT ALLOW_OUTPUT)
    message(FATAL_ERROR "the output folder ${OUTDIR} was written: ${any}")
  endif()
endif()
