// Cleaned triangles and welded segments become targets (mesh_assembly.hpp).
#include "mesh_assembly.hpp"

#include "mesh_cleaning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace anvil::geometry::detail {

std::string format_vec(const Vec3& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z()); }

namespace {

// Welds exactly equal points of a 2-D segment set and drops zero-length segments.
void weld_segments(std::vector<Vec3>& vertices, Segments& segments, std::vector<Vec3>* normals,
                   ImportReport& report) {
  std::map<std::pair<double, double>, std::int64_t> seen;
  std::vector<std::int64_t> remap(vertices.size());
  std::vector<Vec3> welded;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    auto [it, inserted] = seen.try_emplace({vertices[i].x(), vertices[i].y()},
                                           static_cast<std::int64_t>(welded.size()));
    if (inserted) welded.emplace_back(vertices[i].x(), vertices[i].y(), 0.0);
    remap[i] = it->second;
  }
  std::size_t used_before = vertices.size();
  report.merged_vertices += used_before - welded.size();
  Segments kept;
  std::vector<Vec3> kept_normals;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::array<std::int64_t, 2> s{remap[segments[i][0]], remap[segments[i][1]]};
    if (s[0] == s[1]) {
      ++report.degenerate_faces;
      continue;
    }
    kept.push_back(s);
    if (normals) kept_normals.push_back((*normals)[i]);
  }
  vertices = std::move(welded);
  segments = std::move(kept);
  if (normals) *normals = std::move(kept_normals);
}

MeshSurface finish_polylines(std::vector<Vec3> vertices, Segments segments,
                             std::vector<Vec3> normals, ImportReport report) {
  if (segments.empty())
    throw GeometryError(fmt::format("{}: no segment of non-zero length; nothing to touch", report.source));
  std::vector<int> degree(vertices.size(), 0);
  for (const auto& s : segments) {
    ++degree[s[0]];
    ++degree[s[1]];
  }
  std::size_t ends = 0, branch = 0;
  for (const int d : degree) {
    ends += d == 1 ? 1 : 0;
    branch += d > 2 ? 1 : 0;
  }
  // Each open polyline has two ends; each loop none. Count the connected pieces.
  std::vector<std::int64_t> parent(vertices.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<std::int64_t>(i);
  const auto find = [&](std::int64_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& s : segments) parent[find(s[0])] = find(s[1]);
  std::size_t pieces = 0;
  for (std::size_t i = 0; i < parent.size(); ++i)
    pieces += (degree[i] > 0 && find(static_cast<std::int64_t>(i)) == static_cast<std::int64_t>(i)) ? 1 : 0;

  report.dimension = 2;
  report.segments = segments.size();
  report.polylines = pieces;
  report.vertices = vertices.size();
  report.boundary_edges = ends;
  report.non_manifold_edges = branch;  // in 2-D: vertices where more than two segments meet
  report.closed = ends == 0 && branch == 0;
  for (const Vec3& v : vertices) report.bounds.extend(v);
  if (branch > 0)
    report.warnings.push_back(fmt::format(
        "{} vertices join more than two segments: inside/outside is not defined there", branch));
  if (!report.closed && ends > 0)
    report.warnings.push_back(fmt::format(
        "{} open polyline ends: the outward side is given by segment direction (right of travel)", ends));
  MeshSurface out;
  out.report = std::move(report);
  out.vertices = std::move(vertices);
  out.segments = std::move(segments);
  out.segment_normals = std::move(normals);
  return out;
}

// Outward normal of a segment from its direction: to the right of travel.
Vec3 right_normal(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  return Vec3(d.y(), -d.x(), 0.0).normalized();
}

}  // namespace

MeshSurface polylines_from_segments(std::vector<Vec3> vertices, Segments segments,
                                    const MeshOptions& options, ImportReport report) {
  for (const Vec3& v : vertices)
    if (std::abs(v.z()) > 1e-9 * std::max(1.0, v.norm()))
      throw GeometryError(fmt::format(
          "{}: a 2-D polyline must lie in z = 0, but vertex {} is at z = {:.6g} after placement; "
          "fix the file or the placement",
          report.source, format_vec(v), v.z()));
  weld_segments(vertices, segments, nullptr, report);
  std::vector<Vec3> normals;
  normals.reserve(segments.size());
  for (const auto& s : segments) {
    const Vec3 n = right_normal(vertices[s[0]], vertices[s[1]]);
    normals.push_back(options.flip_normals ? Vec3(-n) : n);
  }
  report.flipped = options.flip_normals;
  return finish_polylines(std::move(vertices), std::move(segments), std::move(normals), std::move(report));
}

MeshSurface from_triangles(std::vector<Vec3> vertices, Triangles faces, const MeshOptions& options,
                           ImportReport report) {
  CleanSurface surface =
      clean_triangles(std::move(vertices), std::move(faces), options, report);
  report.triangles = surface.faces.size();
  report.vertices = surface.vertices.size();
  report.closed = surface.closed;
  for (const Vec3& v : surface.vertices) report.bounds.extend(v);
  if (options.dimension == 3) {
    MeshSurface out;
    out.report = std::move(report);
    out.vertices = std::move(surface.vertices);
    out.triangles = std::move(surface.faces);
    return out;
  }

  // A face in the cutting plane has no curve as its cut (the slicer would return its rim).
  const double size = (report.bounds.max - report.bounds.min).norm();
  const auto in_plane = std::count_if(surface.faces.begin(), surface.faces.end(), [&](const auto& f) {
    return std::all_of(f.begin(), f.end(), [&](std::int64_t v) { return std::abs(surface.vertices[v].z()) <= 1e-12 * size; });
  });
  if (in_plane > 0)
    throw GeometryError(fmt::format(
        "{}: {} faces lie in the plane z = 0, whose cut is not a curve; a 2-D target is the cut of a "
        "surface that crosses z = 0 (an extrusion along z): rotate or move the mesh with the placement",
        report.source, in_plane));
  const auto cut = slice_at_z0(surface);
  if (cut.empty())
    throw GeometryError(fmt::format(
        "{}: the plane z = 0 does not cut the mesh (after placement it spans z = {:.6g} .. {:.6g} m); "
        "move it with the placement translation or use dimension 3",
        report.source, report.bounds.min.z(), report.bounds.max.z()));
  // The slice's outward side comes from the 3-D surface: each segment's midpoint lies on a
  // face (or an edge), whose normal, projected into the plane, says which side is out.
  const TriangleMeshTarget solid(surface.vertices, surface.faces, surface.closed);
  std::vector<Vec3> pts;
  Segments segs;
  std::vector<Vec3> normals;
  for (const auto& line : cut) {
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Vec3 &a = line[i], &b = line[i + 1];
      if ((b - a).norm() == 0.0) continue;
      const auto hit = solid.closest_in_body(0.5 * (a + b), std::numeric_limits<double>::infinity(), -1);
      const Vec3 r = right_normal(a, b);
      normals.push_back(hit && hit->normal.dot(r) < 0.0 ? Vec3(-r) : r);
      segs.push_back({static_cast<std::int64_t>(pts.size()), static_cast<std::int64_t>(pts.size() + 1)});
      pts.push_back(a);
      pts.push_back(b);
    }
  }
  // Welding the slice's own segment ends is bookkeeping, not a fix to the file: not reported.
  ImportReport scratch;
  weld_segments(pts, segs, &normals, scratch);
  report.bounds = Aabb{};
  return finish_polylines(std::move(pts), std::move(segs), std::move(normals), std::move(report));
}

}  // namespace anvil::geometry::detail
