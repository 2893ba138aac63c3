cmake_minimum_required(VERSION 3.25)
project(Anvil VERSION 0.1.0
        DESCRIPTION "SPH impact and forming against rigid tools of any shape"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ANVIL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANVIL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ANVIL_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(ANVIL_MPI "Distributed runs over MPI ranks (OpenMPI and Zoltan)" OFF)

include(cmake/AnvilDependencies.cmake)
include(cmake/AnvilWarnings.cmake)
include(cmake/AnvilFuzz.cmake)

add_subdirectory(geometry)
add_subdirectory(src)
add_subdirectory(tools)

if(ANVIL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ANVIL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
