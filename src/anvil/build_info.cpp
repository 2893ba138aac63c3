#include "anvil/build_info.hpp"

#include "anvil/isa.hpp"

#include "anvil/geometry/versions.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <vtkVersion.h>

#if ANVIL_WITH_MPI
#include <mpi.h>
#include <zoltan.h>
#endif

#ifndef ANVIL_VERSION
#error "ANVIL_VERSION must be defined by the build"
#endif

namespace anvil {

namespace {
std::string distributed() {
#if ANVIL_WITH_MPI
  char library[MPI_MAX_LIBRARY_VERSION_STRING] = {};
  int length = 0;
  MPI_Get_library_version(library, &length);
  std::string name(library, static_cast<std::size_t>(length));
  name = name.substr(0, name.find(','));  // "Open MPI v4.1.4"
  return fmt::format("{}, Zoltan {:.2f}", name, ZOLTAN_VERSION_NUMBER);
#else
  return "off (built without ANVIL_MPI)";
#endif
}
}  // namespace

std::string build_info() {
  const auto geo = geometry::library_versions();
  return fmt::format(
      "anvil {}\n"
      "  CGAL   {}\n"
      "  assimp {}\n"
      "  VTK    {}\n"
      "  Eigen  {}.{}.{}\n"
      "  vector code: {}\n"
      "  distributed runs: {}\n",
      ANVIL_VERSION, geo.cgal, geo.assimp, vtkVersion::GetVTKVersion(), EIGEN_WORLD_VERSION,
      EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, isa_name(active_isa()), distributed());
}

}  // namespace anvil
