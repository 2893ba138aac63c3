#pragma once
// From placed vertices and faces to the surface a target is built on (mesh_assembly.cpp): a
// triangle surface is cleaned (mesh_cleaning.cpp) and, in 2-D, sliced by z = 0; segments
// are welded into polylines whose outward side is known. Internal to geometry/.

#include "anvil/geometry/mesh_import.hpp"
#include "mesh_targets.hpp"

#include <string>
#include <vector>

namespace anvil::geometry::detail {

// "(x, y, z)" with 6 significant digits, as messages and the report quote a point.
std::string format_vec(const Vec3& v);

// The cleaned surface in 3-D, or its cut by z = 0 in 2-D (options.dimension).
MeshSurface from_triangles(std::vector<Vec3> vertices, Triangles faces, const MeshOptions& options,
                            ImportReport report);

// Segments in z = 0 as a 2-D surface, outward to the right of travel (or the left with
// options.flip_normals).
MeshSurface polylines_from_segments(std::vector<Vec3> vertices, Segments segments, const MeshOptions& options,
                                     ImportReport report);

// Triangles given in memory (make_mesh_target, make_solid), checked like a file's.
MeshSurface surface_in_memory(const std::vector<Vec3>& vertices, const Triangles& triangles,
                              const MeshOptions& options, const std::string& name);

}  // namespace anvil::geometry::detail
