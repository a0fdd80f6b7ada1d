cmake_minimum_required(VERSION 3.25)
project(granshear VERSION 0.1.0 LANGUAGES C CXX)

option(GS_BUILD_TESTS "Build the test suites" ON)
option(GS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GS_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(GS_NATIVE "Compile the simulator engine for this machine's processor (-march=native)" ON)
option(GS_FUZZ "Build the libFuzzer targets (clang; tests/fuzz/run_fuzz.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_library(gs_warnings INTERFACE)
target_compile_options(gs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${GS_WARNINGS_AS_ERRORS}>:-Werror>)
if(GS_SANITIZE)
  target_compile_options(gs_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(gs_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(GS_FUZZ)
  # Coverage for the fuzzer and both sanitizers on everything it links; an error is a crash.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

configure_file(lib/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)

add_library(gs_lib STATIC
  lib/box.cpp
  lib/frame.cpp
  lib/stream.cpp
  lib/h5.cpp
  lib/archive.cpp
  lib/archive_reader.cpp
  lib/trajectory.cpp
  lib/cli.cpp
  lib/run_parameters.cpp
  lib/run.cpp
  lib/text_file.cpp
  lib/whole_output.cpp
)
target_include_directories(gs_lib PUBLIC lib ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(gs_lib SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(gs_lib PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB Boost::program_options PUBLIC gs_warnings)
target_compile_definitions(gs_lib PRIVATE ${HDF5_DEFINITIONS})

include(sim/sources.cmake)
include(analyze/sources.cmake)
option(GS_PYTHON "Build the Python module granshear._core (docs/python.md)" ON)
if(GS_PYTHON)
  # Debian's interpreter, whose packages (numpy, pytest, h5py) the module and its tests use,
  # whatever python3 comes first on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  include(python/sources.cmake)
endif()

if(GS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
