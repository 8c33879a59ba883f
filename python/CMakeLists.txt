# The Python module `snakesim` (issue 13, docs/python.md): pybind11 bindings
# (Debian pybind11-dev) of the scenario reader, the run, the sweep and the
# engine (Model/Data, kinematics, ABA, RNEA, CRBA, step). The package is laid
# out in the build tree as BUILD/python/snakesim/ (the compiled _snakesim
# module beside the pure-Python files), so PYTHONPATH=BUILD/python imports it;
# `cmake --install` puts the same package on the interpreter's path.

# no link-time optimisation (pybind11's default): the module is thin glue over
# the library, and an LTO link costs minutes on a small machine
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(_snakesim MODULE bindings.cpp)
target_link_libraries(_snakesim PRIVATE snakesim::snakesim)
# The module is a shared object that links the static library, so the
# library is compiled position-independent (-fPIC) when the module is built
# (the CLI, the benchmarks and the tests then link the same objects).
set_target_properties(snakesim_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
# -fPIC alone lets GCC assume any global function may be interposed, so it
# stops inlining them within their own file (GroundFriction::linkForce_L into
# apply, measured: +7 % instructions per demo step under callgrind). The
# library never relies on interposition.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(snakesim_lib PRIVATE -fno-semantic-interposition)
endif()
target_compile_options(_snakesim PRIVATE -Wall -Wextra)

set(SNAKESIM_PY_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/snakesim)
set_target_properties(_snakesim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SNAKESIM_PY_PACKAGE})
file(GLOB SNAKESIM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/snakesim/*.py)
# the pure-Python part is copied beside the module on every build
add_custom_target(snakesim_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SNAKESIM_PY_PACKAGE}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SNAKESIM_PY_SOURCES} ${SNAKESIM_PY_PACKAGE}
  COMMENT "snakesim Python package in ${SNAKESIM_PY_PACKAGE}")
# the CLI too: python3 -m snakesim runs it
add_dependencies(_snakesim snakesim snakesim_python_files)

# Installed under PREFIX/lib/pythonX.Y/dist-packages: on Debian's python3
# path for the default prefix /usr/local and for /usr; for another prefix P,
# PYTHONPATH=P/lib/pythonX.Y/dist-packages (docs/python.md). `python3 -m
# snakesim` finds the installed CLI in PREFIX/bin from there.
set(SNAKESIM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "where cmake --install puts the snakesim Python package (relative to the prefix, or absolute)")
install(TARGETS _snakesim LIBRARY DESTINATION ${SNAKESIM_PYTHON_INSTALL_DIR}/snakesim)
install(FILES ${SNAKESIM_PY_SOURCES} DESTINATION ${SNAKESIM_PYTHON_INSTALL_DIR}/snakesim)

if(SNAKESIM_BUILD_TESTS)
  # pytest (Debian python3-pytest) on the build tree's package
  # Under the sanitizers the interpreter is not instrumented: the ASan runtime
  # must be loaded first (LD_PRELOAD), with libstdc++ right after it (else its
  # __cxa_throw interceptor finds no real function when the module throws and
  # ASan aborts on a CHECK), and CPython's own allocations that live
  # to exit are not leaks of the module (detect_leaks=0; the C++ tests check
  # leaks). SNAKESIM_SANITIZED tells the tests that measure RSS to skip.
  set(SNAKESIM_PY_SANITIZER_ENV "")
  if(SNAKESIM_SANITIZE MATCHES "address")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE SNAKESIM_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE SNAKESIM_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(SNAKESIM_PY_SANITIZER_ENV "LD_PRELOAD=${SNAKESIM_LIBASAN} ${SNAKESIM_LIBSTDCXX}"
        ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 SNAKESIM_SANITIZED=1)
  endif()
  add_test(NAME python_pytest
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
            SNAKESIM_BINARY=$<TARGET_FILE:snakesim> SNAKESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            ${SNAKESIM_PY_SANITIZER_ENV}
            ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 900)
endif()
