# Every dependency comes from Debian 12's packages (tools/debian-packages.txt).

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# OpenCASCADE reads STEP and IGES (libocct-data-exchange-dev, libocct-modeling-algorithms-dev).
# Visualization and ApplicationFramework are not linked: DataExchange's target file names
# their targets, and fails without them.
# Its config also adds its own build's definitions (HAVE_TK, OCC_CONVERT_SIGNALS, ...) to
# every target of this directory in RelWithDebInfo builds: they are not ours, so undone.
get_directory_property(_anvil_definitions COMPILE_DEFINITIONS)
find_package(OpenCASCADE REQUIRED COMPONENTS FoundationClasses ModelingData ModelingAlgorithms
             Visualization ApplicationFramework DataExchange)
set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_anvil_definitions}")

# libvtk9-dev conflicts with ParaView's Python package on Debian 12, so VTK is taken from
# paraview-dev first (the same VTK that pvpython reads our files with) and from
# libvtk9-dev otherwise.
set(_anvil_vtk_hints)
foreach(_pv_dir IN ITEMS paraview-5.11 paraview-5.10 paraview)
  list(APPEND _anvil_vtk_hints
       "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/${_pv_dir}/vtk")
endforeach()
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc IOXML
             HINTS ${_anvil_vtk_hints})

# Distributed runs: MPI (Debian's OpenMPI) for the processes and messages, Zoltan (Debian's
# libtrilinos-zoltan-dev) for the partition. Zoltan's own CMake package names static Scotch
# libraries that Debian does not install with it, so the library is found directly; it
# carries its own run-time dependencies.
if(ANVIL_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the removed C++ bindings
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_path(ANVIL_ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos REQUIRED)
  find_library(ANVIL_ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan REQUIRED)
  add_library(anvil_zoltan UNKNOWN IMPORTED)
  set_target_properties(anvil_zoltan PROPERTIES IMPORTED_LOCATION "${ANVIL_ZOLTAN_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${ANVIL_ZOLTAN_INCLUDE_DIR}")
  find_program(ANVIL_MPIEXEC NAMES mpirun mpiexec REQUIRED)
endif()

if(ANVIL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ANVIL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

if(ANVIL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
