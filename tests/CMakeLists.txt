find_package(GTest REQUIRED)
include(GoogleTest)

# Reference formulations of the papers (Drake's multibody/benchmarks): test
# oracles, not part of the library.
file(GLOB SNAKESIM_ORACLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oracles/*.cpp)
list(FILTER SNAKESIM_ORACLE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(snakesim_oracles STATIC ${SNAKESIM_ORACLE_SOURCES})
target_include_directories(snakesim_oracles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(snakesim_oracles PUBLIC snakesim::snakesim)

# One test executable per test file under tests/<folder>/, registered by name.
# Tests named *mjcf* check exports with libmujoco (as bench/ does for *mujoco*).
file(GLOB_RECURSE SNAKESIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
find_library(MUJOCO_LIBRARY NAMES mujoco)
foreach(src ${SNAKESIM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "mjcf" AND NOT MUJOCO_LIBRARY)
    message(WARNING "libmujoco not found: ${name} is not built")
    continue()
  endif()
  add_executable(${name} ${src})
  if(name MATCHES "mjcf")
    target_link_libraries(${name} PRIVATE ${MUJOCO_LIBRARY})
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE snakesim_oracles snakesim::snakesim GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SNAKESIM_BINARY="$<TARGET_FILE:snakesim>"
    SNAKESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_dependencies(${name} snakesim)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Extra ctest entries (browser tests, CLI checks) live in tests/*.cmake.
file(GLOB SNAKESIM_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${SNAKESIM_TEST_CMAKE})
  include(${f})
endforeach()
