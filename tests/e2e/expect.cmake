# Run one command and check its exit status and output (stdout and stderr together).
#   cmake -DCMD="a|b|c" [-DWORKDIR=dir] -DEXIT_CODE=n [-DMATCH=regex] [-DREJECT=regex]
#         [-DCOUNT_REGEX=regex -DCOUNT=n] -P expect.cmake
# CMD separates the arguments with '|'. CMake regexes: '.' also matches a newline.
string(REPLACE "|" ";" cmd "${CMD}")
if(NOT WORKDIR)
  set(WORKDIR .)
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
