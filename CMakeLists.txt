cmake_minimum_required(VERSION 3.25)
project(snakesim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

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
# installed and exported as snakesim::snakesim (libsnakesim.a), see "Installation" below
set_target_properties(snakesim_lib PROPERTIES OUTPUT_NAME snakesim EXPORT_NAME snakesim)
target_include_directories(snakesim_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(snakesim_lib PUBLIC cxx_std_20)
target_link_libraries(snakesim_lib PUBLIC Eigen3::Eigen fmt::fmt yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
# SUNDIALS (Debian libsundials-dev 6.x) for the stiff integrators (src/integrators/sundials.cpp).
# Its libraries ride on an interface target, so that the installed package
# finds them again on the user's machine (cmake/snakesimConfig.cmake.in)
# instead of carrying this machine's paths.
find_path(SUNDIALS_INCLUDE_DIR arkode/arkode_arkstep.h REQUIRED)
add_library(snakesim_sundials INTERFACE)
set_target_properties(snakesim_sundials PROPERTIES EXPORT_NAME sundials)
set(SNAKESIM_SUNDIALS_LIBS sundials_arkode sundials_cvode sundials_nvecserial)
foreach(lib ${SNAKESIM_SUNDIALS_LIBS})
  find_library(SNAKESIM_${lib} ${lib} REQUIRED)
  target_link_libraries(snakesim_sundials INTERFACE $<BUILD_INTERFACE:${SNAKESIM_${lib}}>)
endforeach()
target_link_libraries(snakesim_lib PUBLIC snakesim_sundials)
target_include_directories(snakesim_lib PRIVATE ${SUNDIALS_INCLUDE_DIR})
# NLopt (Debian libnlopt-cxx-dev) for the derivative-free optimisers of `snakesim optimise` (src/studies/search.cpp)
find_package(NLopt REQUIRED)
if(TARGET NLopt::nlopt)
  target_link_libraries(snakesim_lib PUBLIC NLopt::nlopt)
else()
  target_link_libraries(snakesim_lib PUBLIC NLopt::nlopt_cxx)
endif()
target_compile_options(snakesim_lib PRIVATE -Wall -Wextra -Wpedantic)
if(SNAKESIM_SANITIZE)
  # a sanitized libsnakesim.a needs the sanitizer runtimes in whatever links
  # it (the installed package too), and its users compiled the same way:
  # Eigen picks its allocator by __SANITIZE_ADDRESS__ (Memory.h), so a Data
  # made inside the library and freed by inline code of an unsanitized user
  # is a bad free. (In this tree every target has them already.)
  target_compile_options(snakesim_lib INTERFACE $<INSTALL_INTERFACE:-fsanitize=${SNAKESIM_SANITIZE}>)
  target_link_options(snakesim_lib INTERFACE $<INSTALL_INTERFACE:-fsanitize=${SNAKESIM_SANITIZE}>)
  set(SNAKESIM_PC_SANITIZE " -fsanitize=${SNAKESIM_SANITIZE}")
endif()
# SNAKESIM_SOURCE_DIR (the experiments/ of this checkout) is for the tests of this build tree only
target_compile_definitions(snakesim_lib PUBLIC $<BUILD_INTERFACE:SNAKESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}">
                                        PRIVATE SNAKESIM_VERSION="${PROJECT_VERSION}")

# MPI (Debian libopenmpi-dev), optional: `mpirun -np K snakesim sweep|taguchi ...` spreads a
# study's cases over ranks (src/studies/distributed.cpp); without it studies run in one process.
option(SNAKESIM_WITH_MPI "Build the MPI study runner when MPI is found" ON)
if(SNAKESIM_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(SNAKESIM_WITH_MPI AND MPI_CXX_FOUND)
  message(STATUS "snakesim: MPI found, studies can run across ranks")
  target_link_libraries(snakesim_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(snakesim_lib PUBLIC SNAKESIM_HAS_MPI=1)
  find_program(SNAKESIM_MPIRUN NAMES mpirun mpiexec)
else()
  target_compile_definitions(snakesim_lib PUBLIC SNAKESIM_HAS_MPI=0)
endif()

# The command-line program.
file(GLOB SNAKESIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(snakesim ${SNAKESIM_APP_SOURCES})
target_link_libraries(snakesim PRIVATE snakesim::snakesim CLI11::CLI11)
target_compile_options(snakesim PRIVATE -Wall -Wextra)
set_target_properties(snakesim PROPERTIES EXPORT_NAME cli)

# Installation (docs/library.md): `cmake --install build --prefix P` puts the
# library, every public header (the whole include/snakesim tree), the CLI, a
# CMake package (find_package(snakesim CONFIG) -> snakesim::snakesim, and
# snakesim::cli for the program) and a pkg-config file under P.
set(SNAKESIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/snakesim)
install(TARGETS snakesim_lib snakesim_sundials snakesim EXPORT snakesimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/snakesim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT snakesimTargets NAMESPACE snakesim:: DESTINATION ${SNAKESIM_CMAKE_DIR})
# the optional MPI dependency of the installed library
if(SNAKESIM_WITH_MPI AND MPI_CXX_FOUND)
  set(SNAKESIM_PKG_MPI TRUE)
  set(SNAKESIM_PC_MPI " mpi-cxx")
else()
  set(SNAKESIM_PKG_MPI FALSE)
  set(SNAKESIM_PC_MPI "")
endif()
configure_package_config_file(cmake/snakesimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/snakesimConfig.cmake
  INSTALL_DESTINATION ${SNAKESIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/snakesimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/snakesimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/snakesimConfigVersion.cmake
  DESTINATION ${SNAKESIM_CMAKE_DIR})
# pkg-config: relocatable (prefix from the file's own place), static library
file(RELATIVE_PATH SNAKESIM_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" SNAKESIM_PC_TO_PREFIX "${SNAKESIM_PC_TO_PREFIX}")
list(TRANSFORM SNAKESIM_SUNDIALS_LIBS PREPEND "-l" OUTPUT_VARIABLE SNAKESIM_PC_SUNDIALS)
list(JOIN SNAKESIM_PC_SUNDIALS " " SNAKESIM_PC_SUNDIALS)
configure_file(cmake/snakesim.pc.in ${CMAKE_CURRENT_BINARY_DIR}/snakesim.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/snakesim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()

# The Python module (python/, docs/python.md) when pybind11 and Debian's
# Python 3 with NumPy are found.
option(SNAKESIM_WITH_PYTHON "Build the Python module when pybind11 is found" ON)
if(SNAKESIM_WITH_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
endif()

if(SNAKESIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SNAKESIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SNAKESIM_WITH_PYTHON AND Python3_FOUND AND pybind11_FOUND)
  message(STATUS "snakesim: Python module with ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
  add_subdirectory(python)
endif()
if(SNAKESIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
