# docs/convergence.md (issue 23 item 2) is rendered from the convergence.json
# files kept under docs/convergence/ by scripts/gen_convergence_doc.py; the
# check fails when the page is not what they render to, or an experiment file
# changed since its studies ran (it does not rerun the studies: minutes).
add_test(NAME convergence_doc
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/gen_convergence_doc.py check)
# the check itself can fail: a page that is not the generated one (the README) must be rejected
add_test(NAME convergence_doc_check_rejects_other_page
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/gen_convergence_doc.py check ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(convergence_doc_check_rejects_other_page PROPERTIES WILL_FAIL TRUE)
# one short real run end to end: the three studies of the demo at 0.5 s, the
# rendered row against numbers recomputed from the studies' CSV files
add_test(NAME convergence_doc_selftest
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/gen_convergence_doc.py selftest
                 $<TARGET_FILE:snakesim> ${CMAKE_CURRENT_BINARY_DIR}/tmp/convergence_doc)
set_tests_properties(convergence_doc_selftest PROPERTIES TIMEOUT 300)
