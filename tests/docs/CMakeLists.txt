# The documentation check (label docs; also the length of the source files, at the end): every relative link of README.md and docs/**/*.md
# resolves to a file of the repository (and an #anchor to a heading of it), and no file of the
# repository refers to a file outside it. check_links.py prints each offence as file:line: what.
add_test(NAME docs_links
         COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS docs TIMEOUT 120)

# The checker itself: small trees with one offence each, and a copy of the repository with a
# broken link, must be caught; the clean tree must pass.
add_test(NAME docs_links_detects_errors
         COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_links_test.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/links_test)
set_tests_properties(docs_links_detects_errors PROPERTIES LABELS docs TIMEOUT 300)

# One job per file: no C++ file of src or include over 600 lines; and the check can fail (a
# limit every file exceeds must be reported).
add_test(NAME source_file_lengths
         COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_file_lengths.py
                 ${PROJECT_SOURCE_DIR} 600)
set_tests_properties(source_file_lengths PROPERTIES LABELS docs TIMEOUT 60)
add_test(NAME source_file_lengths_detects
         COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_file_lengths.py
                 ${PROJECT_SOURCE_DIR} 1)
# (Passes only when it reports files over the limit, not on any failure of the checker.)
set_tests_properties(source_file_lengths_detects PROPERTIES LABELS docs TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "file\\(s\\) checked, [1-9][0-9]* over 1 lines")
