# docs/reproduction.md is generated from the committed ledger
# (docs/reproduction_ledger.csv) by experiments/ledger.py; the test regenerates
# it and fails when they disagree (it does not rerun the simulations).
add_test(NAME reproduction_ledger_docs
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/experiments/ledger.py check
                 ${PROJECT_SOURCE_DIR}/docs/reproduction_ledger.csv ${PROJECT_SOURCE_DIR}/docs/reproduction.md)
# the check itself can fail: a page that is not the ledger's (the README) must be rejected
add_test(NAME reproduction_ledger_check_rejects_other_page
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/experiments/ledger.py check
                 ${PROJECT_SOURCE_DIR}/docs/reproduction_ledger.csv ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(reproduction_ledger_check_rejects_other_page PROPERTIES WILL_FAIL TRUE)
