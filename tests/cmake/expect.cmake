# Run one command, then check its exit status, its output (stdout and stderr together) and what
# it left in its output folder. thinshell_test() (ThinshellTest.cmake) writes these command lines.
#   cmake -DCMD="a|b|c" -DEXIT_CODE=n [-DWORKDIR=dir] [-DMATCH=regex] [-DREJECT=regex]
#         [-DCOUNT_REGEX=regex -DCOUNT=n] [-DOUTDIR=dir [-DALLOW_OUTPUT=1]] -P expect.cmake
# CMD separates the arguments with '|'. CMake regexes: '.' also matches a newline.
# With OUTDIR, the folder is removed before the run, and after it must hold no temporary file
# and, unless ALLOW_OUTPUT, no file at all (errors found before the solve must not touch it).
string(REPLACE "|" ";" cmd "${CMD}")
if(NOT WORKDIR)
  set(WORKDIR .)
endif()
if(DEFINED OUTDIR)
  file(REMOVE_RECURSE "${OUTDIR}")
endif()
execute_process(COMMAND ${cmd} WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
message("${out}")
if(NOT "${rc}" STREQUAL "${EXIT_CODE}")
  message(FATAL_ERROR "exit status ${rc}, expected ${EXIT_CODE}")
endif()
if(DEFINED MATCH AND NOT out MATCHES "${MATCH}")
  message(FATAL_ERROR "the output does not match: ${MATCH}")
endif()
if(DEFINED REJECT AND out MATCHES "${REJECT}")
  message(FATAL_ERROR "the output matches what it must not: ${REJECT}")
endif()
if(DEFINED COUNT_REGEX)
  string(REGEX MATCHALL "${COUNT_REGEX}" found "${out}")
  list(LENGTH found n)
  if(NOT n EQUAL COUNT)
    message(FATAL_ERROR "'${COUNT_REGEX}' appears ${n} times, expected ${COUNT}")
  endif()
endif()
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
