# cmake -P script run by ctest (tests/install.cmake). Every failed step stops
# it with FATAL_ERROR, so ctest sees a non-zero exit.
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# 1. install into a fresh prefix
run("cmake --install" ${CMAKE_COMMAND} --install ${SNAKESIM_BUILD_DIR} --prefix ${prefix})
foreach(f bin/snakesim ${LIBDIR}/libsnakesim.a ${LIBDIR}/cmake/snakesim/snakesimConfig.cmake
          ${LIBDIR}/cmake/snakesim/snakesimTargets.cmake ${LIBDIR}/pkgconfig/snakesim.pc
          include/snakesim/model/model.hpp include/snakesim/io/mjcf.hpp include/snakesim/environment/force_element.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
# the installed tree is the public headers only (src/ is internal) and carries no path of this checkout
file(GLOB_RECURSE internal ${prefix}/include/*.cpp ${prefix}/include/*/map_reader.hpp)
if(internal)
  message(FATAL_ERROR "internal files installed: ${internal}")
endif()
file(READ ${prefix}/${LIBDIR}/cmake/snakesim/snakesimTargets.cmake targets)
string(FIND "${targets}" "${SNAKESIM_SOURCE_DIR}" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "snakesimTargets.cmake refers to the source tree ${SNAKESIM_SOURCE_DIR}")
endif()

# 2. the installed CLI runs on its own
run("installed snakesim validate" ${prefix}/bin/snakesim validate ${SNAKESIM_SOURCE_DIR}/experiments/demo_serpentine_002.yaml)
message(STATUS "installed CLI: ${run_output}")

# 3. examples/external against the package: find_package(snakesim CONFIG)
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configure examples/external" ${CMAKE_COMMAND} -S ${SNAKESIM_SOURCE_DIR}/examples/external -B ${WORK}/build
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} ${launcher})
run("build examples/external" ${CMAKE_COMMAND} --build ${WORK}/build)
run("external_example (CMake package)" ${WORK}/build/external_example
    ${SNAKESIM_SOURCE_DIR}/experiments/demo_serpentine_002.yaml 1)
message(STATUS "${run_output}")
if(NOT run_output MATCHES "external_example: demo_serpentine_002 robot, .*forward velocity [-0-9.]+ m/s.*\\(completed\\)")
  message(FATAL_ERROR "unexpected output of external_example: ${run_output}")
endif()

# 4. the same program with pkg-config's flags
find_program(PKG_CONFIG pkg-config)
if(NOT PKG_CONFIG)
  message(FATAL_ERROR "pkg-config not found")
endif()
set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
run("pkg-config" ${PKG_CONFIG} --cflags --libs snakesim)
string(STRIP "${run_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run("compile with pkg-config" ${LAUNCHER} ${CXX} -O2 ${SNAKESIM_SOURCE_DIR}/examples/external/main.cpp
    -o ${WORK}/external_example_pkgconfig ${flags})
run("external_example (pkg-config)" ${WORK}/external_example_pkgconfig
    ${SNAKESIM_SOURCE_DIR}/experiments/demo_serpentine_002.yaml 1)
message(STATUS "${run_output}")

# 5. docs/library.md shows the example's files verbatim
file(READ ${SNAKESIM_SOURCE_DIR}/docs/library.md doc)
foreach(f CMakeLists.txt main.cpp)
  file(READ ${SNAKESIM_SOURCE_DIR}/examples/external/${f} text)
  string(FIND "${doc}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "docs/library.md does not show examples/external/${f} as it is")
  endif()
endforeach()
