# The example of docs/mjcf.md (examples/mjcf/mjcf_example.cpp): built against
# libmujoco and run on the demo scenario by ctest (tests/io/mjcf_test.cpp checks
# that the doc shows this file verbatim).
if(MUJOCO_LIBRARY)
  add_executable(mjcf_example ${PROJECT_SOURCE_DIR}/examples/mjcf/mjcf_example.cpp)
  target_link_libraries(mjcf_example PRIVATE snakesim::snakesim ${MUJOCO_LIBRARY})
  add_test(NAME mjcf_doc_example
           COMMAND mjcf_example ${PROJECT_SOURCE_DIR}/experiments/demo_serpentine_002.yaml mjcf_doc_example.xml
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mjcf_doc_example PROPERTIES PASS_REGULAR_EXPRESSION "MuJoCo ran demo_serpentine_002 for 0.50 s")
endif()
