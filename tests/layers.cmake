# No include points up a layer (docs/architecture.md): the checker over the
# tree, and over a fixture with one upward include, which it must reject.
add_test(NAME include_layers COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
add_test(NAME include_layers_rejects_an_upward_include
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/fixture_bad -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
set_tests_properties(include_layers_rejects_an_upward_include PROPERTIES WILL_FAIL TRUE)
# docs/scenario_format.md's key tables are the schema's (snakesim keys --markdown)
add_test(NAME docs_keys_match_the_schema
         COMMAND ${CMAKE_COMMAND} -DSNAKESIM=$<TARGET_FILE:snakesim> -DDOC=${CMAKE_SOURCE_DIR}/docs/scenario_format.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_keys_doc.cmake)
# docs/output_formats.md's trajectory column table is what the writers write
# (snakesim validate --columns on every experiment file), and its text names
# no column that none writes
add_test(NAME output_columns_doc
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/gen_columns_doc.py --check $<TARGET_FILE:snakesim>)
