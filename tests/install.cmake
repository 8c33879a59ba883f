# The installed package (docs/library.md): `cmake --install` of this build into
# a fresh prefix, then examples/external configured and built against it with
# find_package(snakesim CONFIG) and again with pkg-config, and run on the demo
# scenario (tests/install/run_external.cmake does the steps and checks).
add_test(NAME install_external_example
  COMMAND ${CMAKE_COMMAND}
    -DSNAKESIM_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DSNAKESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_external
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DCXX=${CMAKE_CXX_COMPILER}
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_external.cmake)
set_tests_properties(install_external_example PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
