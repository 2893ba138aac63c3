# The SPH solver library and the `anvil` executable. Nothing here includes CGAL or assimp:
# rigid geometry is reached through anvil::geometry's Eigen-only interface.
file(GLOB_RECURSE anvil_solver_sources CONFIGURE_DEPENDS anvil/*.cpp)
add_library(anvil_solver ${anvil_solver_sources})
add_library(anvil::solver ALIAS anvil_solver)
target_include_directories(anvil_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(anvil_solver PRIVATE ANVIL_VERSION="${PROJECT_VERSION}")
target_link_libraries(anvil_solver
  PUBLIC anvil::geometry Eigen3::Eigen fmt::fmt yaml-cpp OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOXML)
anvil_target_warnings(anvil_solver)
if(ANVIL_MPI)
  target_link_libraries(anvil_solver PUBLIC MPI::MPI_CXX PRIVATE anvil_zoltan)
  target_compile_definitions(anvil_solver PUBLIC ANVIL_WITH_MPI=1)
else()
  target_compile_definitions(anvil_solver PUBLIC ANVIL_WITH_MPI=0)
endif()
# Same bits on every instruction set (isa.hpp, lanes.hpp): no multiply-add is fused unless the
# source says so. sqrt without errno, so that the lanes' square roots are vector instructions
# (a negative argument gives NaN either way). The eight-lane types never cross a call between
# functions built for different instruction sets, so GCC's note on their ABI does not apply.
target_compile_options(anvil_solver PUBLIC -ffp-contract=off -fno-math-errno
  -Wno-psabi)

file(GLOB anvil_app_sources CONFIGURE_DEPENDS app/*.cpp)
add_executable(anvil ${anvil_app_sources})
target_link_libraries(anvil PRIVATE anvil::solver CLI11::CLI11 fmt::fmt)
anvil_target_warnings(anvil)
