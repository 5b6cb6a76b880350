# thinshell_test(): how the suite registers every test but the GoogleTest-discovered ones.
#
# thinshell_test(<name>
#   # what runs: thinshell (or PROGRAM) with ARGS, or COMMAND as it is
#   [NP <n>] [SINGLETON] [PROGRAM <file>] [ARGS <arg>...] [OUTPUT <dir>]
#   [COMMAND <command> <arg>...]
#   # checks of the run itself (the test then runs it through expect.cmake)
#   [EXIT_CODE <rc>] [MATCH <regex>] [REJECT <regex>] [COUNT_REGEX <regex> COUNT <n>]
#   [OUTPUT_AFTER EMPTY|NO_TMP] [WORKDIR <dir>]
#   # properties
#   LABELS <label>... TIMEOUT <s> [FIXTURE <fixture>] [REQUIRES <fixture>...]
#   [PROPERTIES <property> <value> ...]
#   # checkers of the output folder, each a test of its own that needs this one
#   [WARNINGS [<code>...]] [CHECK_TIMEOUT <s>]
#   [CHECK <suffix> <command> <arg>... [CHECK <suffix> <command> <arg>...]...])
#
# The run: PROGRAM (default thinshell) with ARGS, then `-output OUTPUT` when OUTPUT is given.
# NP n: under mpiexec -n n (THINSHELL_MPIEXEC), PROCESSORS n; without NP the program runs alone
# (one process, no mpiexec); SINGLETON: at NP 1 run it alone too (for loops over NP). COMMAND
# instead runs a command as it is (a script, gmsh, a checker); NP then only sets PROCESSORS (for
# a script that starts mpiexec itself).
#
# Checks of the run: with any of EXIT_CODE (default 0), MATCH, REJECT, COUNT_REGEX/COUNT and
# OUTPUT_AFTER, the test is `cmake -D... -P expect.cmake`: the run's exit status must be
# EXIT_CODE, its output (stdout and stderr) must match MATCH, must not match REJECT, and must hold
# COUNT matches of COUNT_REGEX (CMake regexes: '.' matches a newline too; no ';' in them: write
# '.'). OUTPUT_AFTER: the OUTPUT folder is removed before the run, and after it holds no file
# (EMPTY: an error found before the solve) or no temporary file (NO_TMP). WORKDIR: the folder the
# run starts in (through expect.cmake, else the WORKING_DIRECTORY property; default: the build
# folder of the CMakeLists.txt that calls thinshell_test).
#
# Properties: LABELS and TIMEOUT are required. FIXTURE: the fixture this test sets up (default:
# its own name when it has checkers); REQUIRES: the fixtures it needs; PROPERTIES: any other
# (PASS_REGULAR_EXPRESSION, RESOURCE_LOCK, ENVIRONMENT, ...), as set_tests_properties takes them.
#
# Checkers, each a test that requires this one's fixture: WARNINGS [code...], the test
# <name>_warnings (label advice, timeout 60), checks that OUTPUT/summary.json holds exactly these
# model-advice codes (none: no warning, so a false alarm fails it; tests/advice has the cases that
# trigger each). CHECK suffix command...: the test <name>_<suffix> runs the command (which names
# the output folder itself), with this test's LABELS and the timeout CHECK_TIMEOUT (default 60).
# The CHECKs come last; each runs up to the next CHECK.
#
# A one-value keyword given twice counts the last time; a list keyword (ARGS, LABELS, REQUIRES,
# ...) collects every time: a folder can keep the keywords its tests share in a variable, before
# each call's own. Every argument reaches the command whole (a ';' in it too); LABELS and
# REQUIRES are lists.

set(THINSHELL_TEST_EXPECT ${CMAKE_CURRENT_LIST_DIR}/expect.cmake)
set(THINSHELL_TEST_CHECK_WARNINGS ${PROJECT_SOURCE_DIR}/tests/advice/check_warnings.py)

function(thinshell_test name)
  # Split at the first CHECK, each argument escaped so that a ';' in it survives the lists.
  set(head "")
  set(_thinshell_test_checks "")
  set(in_checks FALSE)
  if(ARGC GREATER 1)
    math(EXPR last "${ARGC} - 1")
    foreach(i RANGE 1 ${last})
      string(REPLACE ";" "\\;" arg "${ARGV${i}}")
      if(arg STREQUAL "CHECK")
        set(in_checks TRUE)
      endif()
      if(in_checks)
        list(APPEND _thinshell_test_checks "${arg}")
      else()
        list(APPEND head "${arg}")
      endif()
    endforeach()
  endif()
  _thinshell_test(${name} ${head})
endfunction()

function(_thinshell_test name)
  set(one_value NP PROGRAM OUTPUT EXIT_CODE MATCH REJECT COUNT_REGEX COUNT OUTPUT_AFTER WORKDIR
                TIMEOUT FIXTURE CHECK_TIMEOUT)
  set(lists ARGS COMMAND LABELS REQUIRES PROPERTIES WARNINGS)
  cmake_parse_arguments(PARSE_ARGV 1 T "SINGLETON" "${one_value}" "${lists}")
  set(where "thinshell_test(${name})")
  if(T_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "${where}: unexpected arguments ${T_UNPARSED_ARGUMENTS} "
                        "(a ';' in a regex? write '.' for it)")
  endif()
  set(missing ${T_KEYWORDS_MISSING_VALUES})
  list(REMOVE_ITEM missing WARNINGS)
  if(missing)
    message(FATAL_ERROR "${where}: no value after ${missing}")
  endif()
  if(NOT T_LABELS OR NOT T_TIMEOUT)
    message(FATAL_ERROR "${where}: every test needs LABELS and a TIMEOUT")
  endif()
  string(REPLACE "\\;" ";" labels "${T_LABELS}")
  string(REPLACE "\\;" ";" requires "${T_REQUIRES}")
  foreach(k MATCH REJECT COUNT_REGEX)
    if(T_${k} MATCHES ";")
      message(FATAL_ERROR "${where}: a ';' in ${k} would split it: write '.' for it")
    endif()
  endforeach()
  if(DEFINED T_COUNT_REGEX AND NOT DEFINED T_COUNT OR DEFINED T_COUNT AND NOT DEFINED T_COUNT_REGEX)
    message(FATAL_ERROR "${where}: COUNT_REGEX and COUNT go together")
  endif()
  set(warnings FALSE)
  if(DEFINED T_WARNINGS OR "WARNINGS" IN_LIST T_KEYWORDS_MISSING_VALUES)
    set(warnings TRUE)
  endif()

  # The run's command.
  if(DEFINED T_COMMAND)
    if(DEFINED T_ARGS OR DEFINED T_PROGRAM OR DEFINED T_OUTPUT OR T_SINGLETON)
      message(FATAL_ERROR "${where}: COMMAND runs as it is: no ARGS, PROGRAM, OUTPUT, SINGLETON")
    endif()
    set(cmd "${T_COMMAND}")
  else()
    if(NOT DEFINED T_PROGRAM)
      set(T_PROGRAM $<TARGET_FILE:thinshell_exe>)
    endif()
    set(cmd "")
    if(DEFINED T_NP AND NOT (T_SINGLETON AND T_NP EQUAL 1))
      set(cmd ${THINSHELL_MPIEXEC} -n ${T_NP})
    endif()
    list(APPEND cmd ${T_PROGRAM})
    if(DEFINED T_ARGS)
      list(APPEND cmd "${T_ARGS}")
    endif()
    if(DEFINED T_OUTPUT)
      list(APPEND cmd -output ${T_OUTPUT})
    endif()
  endif()

  # Through expect.cmake when the run itself is checked.
  set(expect FALSE)
  foreach(k EXIT_CODE MATCH REJECT COUNT_REGEX OUTPUT_AFTER)
    if(DEFINED T_${k})
      set(expect TRUE)
    endif()
  endforeach()
  if(expect)
    foreach(arg IN LISTS cmd)
      if(arg MATCHES "[|;]")
        message(FATAL_ERROR "${where}: expect.cmake cannot pass an argument with '|' or ';': "
                            "${arg}")
      endif()
    endforeach()
    if(NOT DEFINED T_EXIT_CODE)
      set(T_EXIT_CODE 0)
    endif()
    string(REPLACE ";" "|" joined "${cmd}")
    set(defs -DCMD=${joined} -DEXIT_CODE=${T_EXIT_CODE})
    if(DEFINED T_WORKDIR)
      list(APPEND defs -DWORKDIR=${T_WORKDIR})
    endif()
    foreach(k MATCH REJECT COUNT_REGEX COUNT)
      if(DEFINED T_${k})
        list(APPEND defs "-D${k}=${T_${k}}")
      endif()
    endforeach()
    if(DEFINED T_OUTPUT_AFTER)
      if(NOT DEFINED T_OUTPUT)
        message(FATAL_ERROR "${where}: OUTPUT_AFTER needs OUTPUT")
      endif()
      list(APPEND defs -DOUTDIR=${T_OUTPUT})
      if(T_OUTPUT_AFTER STREQUAL "NO_TMP")
        list(APPEND defs -DALLOW_OUTPUT=1)
      elseif(NOT T_OUTPUT_AFTER STREQUAL "EMPTY")
        message(FATAL_ERROR "${where}: OUTPUT_AFTER is EMPTY or NO_TMP, not ${T_OUTPUT_AFTER}")
      endif()
    endif()
    set(cmd ${CMAKE_COMMAND} ${defs} -P ${THINSHELL_TEST_EXPECT})
  endif()

  add_test(NAME ${name} COMMAND ${cmd})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${T_TIMEOUT})
  if(DEFINED T_NP)
    set_tests_properties(${name} PROPERTIES PROCESSORS ${T_NP})
  endif()
  if(DEFINED T_WORKDIR AND NOT expect)
    set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${T_WORKDIR})
  endif()
  set(fixture "${T_FIXTURE}")
  list(LENGTH _thinshell_test_checks n_checks)
  if(NOT fixture AND (warnings OR n_checks GREATER 0))
    set(fixture ${name})
  endif()
  if(fixture)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${fixture})
  endif()
  if(requires)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED "${requires}")
  endif()
  if(DEFINED T_PROPERTIES)
    set_tests_properties(${name} PROPERTIES ${T_PROPERTIES})
  endif()

  # The checkers.
  if(warnings)
    if(NOT DEFINED T_OUTPUT)
      message(FATAL_ERROR "${where}: WARNINGS reads the OUTPUT folder: give OUTPUT")
    endif()
    add_test(NAME ${name}_warnings
             COMMAND ${THINSHELL_PYTHON} ${THINSHELL_TEST_CHECK_WARNINGS} ${T_OUTPUT} ${T_WARNINGS})
    set_tests_properties(${name}_warnings PROPERTIES LABELS advice TIMEOUT 60
                         FIXTURES_REQUIRED ${fixture})
  endif()
  if(NOT DEFINED T_CHECK_TIMEOUT)
    set(T_CHECK_TIMEOUT 60)
  endif()
  set(check "")
  foreach(arg IN LISTS _thinshell_test_checks ITEMS CHECK)
    if(arg STREQUAL "CHECK")
      list(LENGTH check n)
      if(n GREATER 0)
        if(n LESS 2)
          message(FATAL_ERROR "${where}: CHECK needs a suffix and a command")
        endif()
        list(GET check 0 suffix)
        string(LENGTH "${suffix};" n)
        string(SUBSTRING "${check}" ${n} -1 check) # (list(POP_FRONT) would lose the escapes)
        add_test(NAME ${name}_${suffix} COMMAND ${check})
        set_tests_properties(${name}_${suffix} PROPERTIES LABELS "${labels}"
                             TIMEOUT ${T_CHECK_TIMEOUT} FIXTURES_REQUIRED ${fixture})
      endif()
      set(check "")
    else()
      string(REPLACE ";" "\\;" arg "${arg}")
      list(APPEND check "${arg}")
    endif()
  endforeach()
endfunction()
