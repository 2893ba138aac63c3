#include "anvil/build_info.hpp"

#include "anvil/isa.hpp"

#include "anvil/geometry/versions.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <vtkVersion.h>

#ifndef ANVIL_VERSION
#error "ANVIL_VERSION must be defined by the build"
#endif

namespace anvil {

std::string build_info() {
  const auto geo = geometry::library_versions();
  return fmt::format(
      "anvil {}\n"
      "  CGAL   {}\n"
      "  assimp {}\n"
      "  VTK    {}\n"
      "  Eigen  {}.{}.{}\n"
      "  vector code: {}\n",
      ANVIL_VERSION, geo.cgal, geo.assimp, vtkVersion::GetVTKVersion(), EIGEN_WORLD_VERSION,
      EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, isa_name(active_isa()));
}

}  // namespace anvil
