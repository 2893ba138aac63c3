#pragma once
// Point membership in a closed CAD volume, to fill a workpiece with particles. The mesh is
// read and cleaned like a target (mesh_import.hpp) and must come out closed, manifold and
// free of self-intersections; the test is CGAL's ray casting (Side_of_triangle_mesh).

#include "anvil/geometry/mesh_import.hpp"

#include <filesystem>
#include <memory>

namespace anvil::geometry {

class Solid {
 public:
  ~Solid();
  Solid(Solid&&) noexcept;
  Solid& operator=(Solid&&) noexcept;

  // True for points inside the volume or on its surface. Safe to call from many threads.
  bool contains(const Vec3& x) const;
  // Bounds of the volume (after placement), metres.
  const Aabb& bounds() const { return bounds_; }
  const ImportReport& report() const { return report_; }

 private:
  friend struct SolidBuilder;
  struct Impl;
  Solid(std::unique_ptr<Impl> impl, ImportReport report);
  std::unique_ptr<Impl> impl_;
  Aabb bounds_;
  ImportReport report_;
};

// Throws GeometryError when the mesh cannot bound a volume (open, non-manifold or
// self-intersecting), naming the file and what was found. options.dimension must be 3.
Solid load_solid(const std::filesystem::path& path, const MeshOptions& options = {});
// load_solid in two steps, the read surface sent between processes in between
// (MeshSurface): read_mesh_surface with the options a solid needs, and the membership test.
MeshSurface read_solid_surface(const std::filesystem::path& path, const MeshOptions& options = {});
Solid make_solid(MeshSurface surface);
Solid make_solid(const std::vector<Vec3>& vertices,
                 const std::vector<std::array<std::int64_t, 3>>& triangles,
                 const MeshOptions& options = {}, const std::string& name = "<triangles in memory>");

}  // namespace anvil::geometry
