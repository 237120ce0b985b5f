# FELT: Field Expression Language Toolkit — resolution-independent volumes.
cmake_minimum_required(VERSION 3.25)
project(felt VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FELT_WERROR "Treat warnings as errors" OFF)
option(FELT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FELT_TSAN "Build with ThreadSanitizer" OFF)
option(FELT_LIBFUZZER "Build the fuzz targets as libFuzzer binaries (clang), with ASan and UBSan" OFF)
option(FELT_BUILD_TESTS "Build the test suite" ON)
option(FELT_BUILD_BENCH "Build the benchmarks" ON)
option(FELT_BUILD_PYTHON "Build the Python module (python/)" ON)
option(FELT_BUILD_LIBRARY "Build libfelt.so and its install rules (cmake --install)" ON)
option(FELT_CCACHE "Compile through ccache where it is installed" OFF)

# ccache (the presets turn it on; scripts/install-deps.sh installs it): a second build on
# this machine compiles only what changed. Paths under the checkout are hashed relative
# to it and the working directory not at all, so clones in other folders share the cache
# (tests/support/test_paths.h keeps the checkout's path out of all but one object file).
if(FELT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(FELT_CCACHE_PROGRAM ccache)
  if(FELT_CCACHE_PROGRAM)
    set(launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${FELT_CCACHE_PROGRAM})
    set(CMAKE_C_COMPILER_LAUNCHER ${launcher})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${launcher})
  endif()
endif()

# --- Dependencies (Debian 12 packages; see scripts/install-deps.sh) -----------------
# TBB and OpenEXR must be found before OpenVDB's module directory joins the module
# path: its stale FindOpenEXR otherwise breaks the Imath includes.
find_package(Threads REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
find_library(FFTW3F_THREADS_LIB fftw3f_threads REQUIRED)
# Blosc, under OpenVDB: the .vdb chunk guard validates compressed chunks with it.
find_library(BLOSC_LIB blosc REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
if(FELT_BUILD_PYTHON)
  # Debian's own interpreter, the one python3-numpy and python3-pytest serve: another
  # python3 (pyenv, conda) may come first on PATH without NumPy.
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the felt module is built for")
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG REQUIRED)
endif()
# The layers' static libraries go into the Python module's and libfelt's shared objects.
if(FELT_BUILD_PYTHON OR FELT_BUILD_LIBRARY)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# --- Warnings and sanitizers as INTERFACE targets -----------------------------------
add_library(felt_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives for std::string concatenation at -O3
# (GCC bug 105651).
target_compile_options(felt_warnings INTERFACE -Wall -Wextra -Wshadow -Werror=switch
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${FELT_WERROR}>:-Werror>)

add_library(felt_sanitize INTERFACE)
if(FELT_SANITIZE)
  target_compile_options(felt_sanitize INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(felt_sanitize INTERFACE -fsanitize=address,undefined)
endif()
if(FELT_TSAN)
  target_compile_options(felt_sanitize INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_compile_definitions(felt_sanitize INTERFACE FELT_TSAN)
  target_link_options(felt_sanitize INTERFACE -fsanitize=thread)
endif()
if(FELT_LIBFUZZER)
  # Coverage for libFuzzer everywhere; the fuzz targets add -fsanitize=fuzzer (its main).
  # No alignment check: clang flags oneTBB's concurrent_hash_map, whose iterators carry
  # small-integer sentinels in pointer fields (OpenVDB's accessor registry uses one);
  # the g++ ASan/UBSan build keeps the check for FELT's own code.
  target_compile_options(felt_sanitize INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize=alignment -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(felt_sanitize INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
endif()

# Results must be bit-identical across machines and thread counts: never let the
# compiler fuse a*b+c differently in vectorised and scalar loop bodies. FELT never
# reads errno, so math calls need not set it (which lets sqrt loops vectorise).
add_library(felt_fp INTERFACE)
target_compile_options(felt_fp INTERFACE -ffp-contract=off -fno-math-errno)

add_subdirectory(src)
add_subdirectory(tools/felt)
if(FELT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FELT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FELT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
