// Point membership for closed volumes (solid.hpp): CGAL ray casting on the cleaned mesh.
#include "anvil/geometry/solid.hpp"

#include "mesh_assembly.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <fmt/format.h>

namespace anvil::geometry {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Epick::Point_3>;

struct Solid::Impl {
  Mesh mesh;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, Epick>> side;
};

Solid::Solid(std::unique_ptr<Impl> impl, ImportReport report)
    : impl_(std::move(impl)), bounds_(report.bounds), report_(std::move(report)) {}
Solid::~Solid() = default;
Solid::Solid(Solid&&) noexcept = default;
Solid& Solid::operator=(Solid&&) noexcept = default;

bool Solid::contains(const Vec3& x) const {
  if (!bounds_.contains(x)) return false;
  return (*impl_->side)(Epick::Point_3(x.x(), x.y(), x.z())) != CGAL::ON_UNBOUNDED_SIDE;
}

namespace {

MeshOptions solid_options(MeshOptions options, const std::string& source) {
  if (options.dimension != 3)
    throw GeometryError(fmt::format("{}: a solid to fill is 3-D; dimension must be 3", source));
  options.check_self_intersections = true;
  return options;
}

void check_volume(const ImportReport& r) {
  std::vector<std::string> problems;
  if (!r.closed) problems.push_back(fmt::format("it is open ({} boundary edges)", r.boundary_edges));
  if (r.non_manifold_edges) problems.push_back(fmt::format("{} non-manifold edges", r.non_manifold_edges));
  if (r.self_intersections) problems.push_back(fmt::format("{} pairs of intersecting faces", r.self_intersections));
  if (!problems.empty())
    throw GeometryError(fmt::format("{}: cannot fill this mesh with particles: {}; it must be one closed, "
                                    "watertight surface (repair it in the CAD tool)",
                                    r.source, fmt::join(problems, ", ")));
}

}  // namespace

struct SolidBuilder {
  static Solid build(MeshSurface surface);
};

Solid SolidBuilder::build(MeshSurface surface) {
  check_volume(surface.report);
  auto impl = std::make_unique<Solid::Impl>();
  std::vector<Mesh::Vertex_index> v;
  v.reserve(surface.vertices.size());
  for (const Vec3& p : surface.vertices) v.push_back(impl->mesh.add_vertex({p.x(), p.y(), p.z()}));
  for (const auto& f : surface.triangles) impl->mesh.add_face(v[f[0]], v[f[1]], v[f[2]]);
  impl->side = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, Epick>>(impl->mesh);
  // The ray-casting tree is built on first use; build it now so that concurrent calls read only.
  const Vec3& corner = surface.report.bounds.min;
  (*impl->side)(Epick::Point_3(corner.x(), corner.y(), corner.z()));
  return Solid(std::move(impl), std::move(surface.report));
}

MeshSurface read_solid_surface(const std::filesystem::path& path, const MeshOptions& options) {
  return read_mesh_surface(path, solid_options(options, path.string()));
}

Solid make_solid(MeshSurface surface) { return SolidBuilder::build(std::move(surface)); }

Solid load_solid(const std::filesystem::path& path, const MeshOptions& options) {
  return make_solid(read_solid_surface(path, options));
}

Solid make_solid(const std::vector<Vec3>& vertices, const std::vector<std::array<std::int64_t, 3>>& triangles,
                 const MeshOptions& options, const std::string& name) {
  return SolidBuilder::build(detail::surface_in_memory(vertices, triangles, solid_options(options, name), name));
}

}  // namespace anvil::geometry
