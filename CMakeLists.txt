cmake_minimum_required(VERSION 3.25)
project(snakesim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SNAKESIM_BUILD_TESTS "Build the test suite" ON)
option(SNAKESIM_BUILD_BENCH "Build the benchmarks" ON)
# Sanitizers for every target, e.g. -DSNAKESIM_SANITIZE=address,undefined
# (scripts/sanitize.sh builds build-asan so and runs the test suite).
set(SNAKESIM_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list for every target (empty: none)")
# libFuzzer build (clang only): the library instrumented for coverage with
# ASan/UBSan, and the fuzz targets in tests/fuzz/; nothing else (scripts/fuzz.sh).
option(SNAKESIM_FUZZ "Build only the library and the libFuzzer targets (clang)" OFF)
if(SNAKESIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SNAKESIM_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(SNAKESIM_BUILD_TESTS OFF)
  set(SNAKESIM_BUILD_BENCH OFF)
  set(SNAKESIM_SANITIZE "address,undefined")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SNAKESIM_SANITIZE)
  add_compile_options(-fsanitize=${SNAKESIM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SNAKESIM_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The library: every .cpp under src/ (one file per component; adding a force
# law is one file plus one registration line).
file(GLOB_RECURSE SNAKESIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(snakesim_lib ${SNAKESIM_SOURCES})
add_library(snakesim::snakesim ALIAS snakesim_lib)
set_target_properties(snakesim_lib PROPERTIES OUTPUT_NAME snakesim)
target_include_directories(snakesim_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(snakesim_lib PUBLIC Eigen3::Eigen fmt::fmt yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
# SUNDIALS (Debian libsundials-dev 6.x) for the stiff integrators (src/integrators/sundials.cpp)
find_path(SUNDIALS_INCLUDE_DIR arkode/arkode_arkstep.h REQUIRED)
foreach(lib sundials_arkode sundials_cvode sundials_nvecserial)
  find_library(SNAKESIM_${lib} ${lib} REQUIRED)
  target_link_libraries(snakesim_lib PUBLIC ${SNAKESIM_${lib}})
endforeach()
target_include_directories(snakesim_lib PRIVATE ${SUNDIALS_INCLUDE_DIR})
target_compile_options(snakesim_lib PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(snakesim_lib PUBLIC SNAKESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" PRIVATE SNAKESIM_VERSION="${PROJECT_VERSION}")

# The command-line program.
file(GLOB SNAKESIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(snakesim ${SNAKESIM_APP_SOURCES})
target_link_libraries(snakesim PRIVATE snakesim::snakesim CLI11::CLI11)
target_compile_options(snakesim PRIVATE -Wall -Wextra)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()

if(SNAKESIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SNAKESIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SNAKESIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
