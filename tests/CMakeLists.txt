# Every test executable is registered with CTest through gtest_discover_tests; each
# library's tests live in their own folder with their own CMakeLists.txt.
#   anvil_add_test(NAME SOURCES ... LIBS ...)
function(anvil_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ANVIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANVIL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  anvil_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Benchmarks print figures and assert nothing about time; they are built, not run, by CTest.
#   anvil_add_benchmark(NAME SOURCES ... LIBS ...)
function(anvil_add_benchmark name)
  if(NOT ANVIL_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE ANVIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  anvil_target_warnings(${name})
endfunction()

anvil_add_test(foundation_linking_test
  SOURCES foundation/linking_test.cpp
  LIBS CGAL::CGAL assimp::assimp VTK::CommonCore VTK::CommonDataModel VTK::IOXML anvil::solver)

add_test(NAME cli_version COMMAND anvil --version)
set_tests_properties(cli_version PROPERTIES
  PASS_REGULAR_EXPRESSION "anvil ${PROJECT_VERSION}.*CGAL.*assimp.*VTK.*Eigen")
add_test(NAME cli_help COMMAND anvil --help)
set_tests_properties(cli_help PROPERTIES PASS_REGULAR_EXPRESSION "--version")

foreach(suite IN ITEMS geometry solver materials bodies scene run output cases cli bench bad_input validation hard forming)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
if(ANVIL_MPI)
  add_subdirectory(parallel)
endif()
