// Reading target meshes with assimp (or a STEP or IGES B-rep with OpenCASCADE) and handing
// the placed triangles or segments on to become a target (mesh_assembly.cpp).
#include "anvil/geometry/mesh_import.hpp"

#include "cad_import.hpp"
#include "file_checks.hpp"
#include "mesh_assembly.hpp"

#include <assimp/Importer.hpp>
#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace anvil::geometry {

double metres_per(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::m: return 1.0;
    case LengthUnit::cm: return 0.01;
    case LengthUnit::mm: return 0.001;
    case LengthUnit::in: return 0.0254;
  }
  return 1.0;
}

const char* to_string(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::m: return "m";
    case LengthUnit::cm: return "cm";
    case LengthUnit::mm: return "mm";
    case LengthUnit::in: return "in";
  }
  return "?";
}

LengthUnit parse_length_unit(std::string_view name) {
  if (name == "m") return LengthUnit::m;
  if (name == "cm") return LengthUnit::cm;
  if (name == "mm") return LengthUnit::mm;
  if (name == "in" || name == "inch") return LengthUnit::in;
  throw GeometryError(fmt::format("unknown length unit '{}': use m, cm, mm or in", name));
}

namespace {

using detail::format_vec;
using detail::Segments;
using detail::Triangles;

void check_options(const MeshOptions& options, const std::string& source) {
  if (options.dimension != 2 && options.dimension != 3)
    throw GeometryError(fmt::format("{}: dimension must be 2 or 3, got {}", source, options.dimension));
  const Placement& p = options.placement;
  if (!(p.scale > 0.0) || !std::isfinite(p.scale))
    throw GeometryError(fmt::format("{}: placement scale must be positive and finite, got {}", source, p.scale));
  if (!p.rotation.allFinite() || !p.translation.allFinite() ||
      !(p.rotation.transpose() * p.rotation).isApprox(Mat3::Identity(), 1e-9) ||
      p.rotation.determinant() < 0.0)
    throw GeometryError(fmt::format(
        "{}: placement rotation must be a proper rotation matrix (orthonormal, determinant +1)", source));
}

// Coordinates the importers let through unchecked (assimp's OBJ reader takes "nan").
void check_finite(const std::vector<Vec3>& vertices, const std::string& source) {
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite()) {
      if (bad++ == 0) first = i;
    }
  if (bad > 0)
    throw GeometryError(fmt::format(
        "{}: {} of {} vertices have NaN or infinite coordinates (the first is vertex {}: {}); "
        "the exporter wrote invalid numbers, repair or re-export the mesh",
        source, bad, vertices.size(), first, format_vec(vertices[first])));
  // Beyond any tool in any length unit (1e9 mm is 1000 km): a damaged file. Such coordinates
  // also make CGAL's exact predicates crawl (the fuzzer's 26-s inside test of a 1e34 sliver).
  constexpr double limit = 1e9;
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (vertices[i].cwiseAbs().maxCoeff() > limit)
      throw GeometryError(fmt::format(
          "{}: vertex {} is at {}, beyond 1e9 in the file's length unit; the file is damaged or "
          "not a mesh of a tool, repair or re-export it",
          source, i, format_vec(vertices[i])));
}

std::vector<Vec3> placed(const std::vector<Vec3>& vertices, const Placement& placement) {
  std::vector<Vec3> out;
  out.reserve(vertices.size());
  for (const Vec3& v : vertices) out.push_back(placement.apply(v));
  return out;
}

MeshSurface read_cad_surface(const std::filesystem::path& path, const std::string& source,
                             const MeshOptions& options) {
  detail::CadTriangles cad = detail::read_cad_file(path, source, options);
  check_finite(cad.vertices, source);
  ImportReport report;
  report.source = source;
  report.format = cad.format;
  report.dimension = options.dimension;
  report.cad = cad.report;
  if (cad.report.max_distance > cad.report.deflection)
    report.warnings.push_back(fmt::format(
        "the tessellation strays up to {:.3g} m from the B-rep, more than the deflection {:.3g} m, after {} "
        "passes down to deflection {:.3g} m",
        cad.report.max_distance, cad.report.deflection, cad.report.passes, cad.report.final_deflection));
  report.input_vertices = cad.vertices.size();
  report.input_triangles = cad.triangles.size();
  return detail::from_triangles(placed(cad.vertices, options.placement), std::move(cad.triangles), options,
                                std::move(report));
}

// assimp 5.2's readers crash, hang, leak or allocate gigabytes on some damaged files: those
// of the formats checked here are refused first.
void check_before_assimp(const std::filesystem::path& path, const std::string& source, std::string ext) {
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".off") detail::check_off_file(path, source);
  if (ext == ".ply") detail::check_ply_file(path, source);
  if (ext == ".obj") detail::check_obj_file(path, source);
  if (ext == ".stl") detail::check_stl_file(path, source);
  if (ext == ".gltf" || ext == ".glb") detail::check_gltf_file(path, source);
}

// The file read and triangulated by assimp, its vertices finite and joined.
const aiScene* read_scene(Assimp::Importer& importer, const std::string& source, const std::string& ext) {
  const auto unreadable = [&] {
    return GeometryError(fmt::format("{}: cannot read the file as {}: {}; the file is damaged or not what "
                                     "its extension says",
                                     source, ext, importer.GetErrorString()));
  };
  const aiScene* scene = importer.ReadFile(source, 0);
  if (!scene) throw unreadable();
  // assimp 5.2's triangulation aborts the process (an ai_assert) on a face of fewer than two
  // vertices, which damaged OFF and PLY files produce: refuse those before it runs.
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      if (scene->mMeshes[m]->mFaces[f].mNumIndices < 2)
        throw GeometryError(fmt::format("{}: face {} has {} vertices (a point, not a surface); the file is "
                                        "damaged, export it again",
                                        source, f + 1, scene->mMeshes[m]->mFaces[f].mNumIndices));
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (!scene) throw unreadable();
  // NaN first: assimp's JoinIdenticalVertices silently merges a NaN vertex into another.
  {
    std::vector<Vec3> raw;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
      for (unsigned v = 0; v < scene->mMeshes[m]->mNumVertices; ++v) {
        const aiVector3D& p = scene->mMeshes[m]->mVertices[v];
        raw.emplace_back(p.x, p.y, p.z);
      }
    check_finite(raw, source);
  }
  // JoinIdenticalVertices undoes the per-corner copies of indexed formats (OBJ, glTF), so
  // the report counts real duplicates. It cannot weld STL facets (their normals differ):
  // the welding that matters is ours (clean_triangles).
  scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  if (!scene)
    throw GeometryError(fmt::format("{}: assimp failed while joining vertices: {}", source, importer.GetErrorString()));
  return scene;
}

// All meshes of the scene in one list: triangles, and the edges of lines and polygons.
struct SceneGeometry {
  std::vector<Vec3> vertices;
  Triangles triangles;
  Segments segments;
};

SceneGeometry collect_geometry(const aiScene& scene) {
  SceneGeometry out;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    const auto offset = static_cast<std::int64_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      out.vertices.emplace_back(mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices == 3)
        out.triangles.push_back({offset + face.mIndices[0], offset + face.mIndices[1], offset + face.mIndices[2]});
      else if (face.mNumIndices >= 2)
        for (unsigned k = 0; k + 1 < face.mNumIndices; ++k)
          out.segments.push_back({offset + face.mIndices[k], offset + face.mIndices[k + 1]});
    }
  }
  return out;
}

}  // namespace

LoadedTarget load_mesh_target(const std::filesystem::path& path, const MeshOptions& options) {
  return make_target(read_mesh_surface(path, options));
}

MeshSurface read_mesh_surface(const std::filesystem::path& path, const MeshOptions& options) {
  const std::string source = path.string();
  check_options(options, source);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw GeometryError(fmt::format("{}: no such file (or not a regular file); check the path", source));
  if (is_cad_file(path)) return read_cad_surface(path, source, options);
  Assimp::Importer importer;
  const std::string ext = path.extension().string();
  if (ext.empty() || !importer.IsExtensionSupported(ext)) {
    std::string known;
    importer.GetExtensionList(known);
    throw GeometryError(fmt::format(
        "{}: unsupported mesh format '{}'; convert it to STL, OBJ, PLY, OFF or glTF, or export STEP or IGES "
        "(assimp reads {})",
        source, ext, known));
  }
  check_before_assimp(path, source, ext);
  SceneGeometry read = collect_geometry(*read_scene(importer, source, ext));

  ImportReport report;
  report.source = source;
  if (const auto* info = importer.GetImporterInfo(importer.GetImporterIndex(ext.c_str())))
    report.format = info->mName;
  report.dimension = options.dimension;
  report.input_vertices = read.vertices.size();
  report.input_triangles = read.triangles.size();
  report.input_segments = read.segments.size();
  if (read.triangles.empty() && read.segments.empty())
    throw GeometryError(fmt::format("{}: the file holds no triangles and no line segments; export the "
                                    "target surface, not an empty scene",
                                    source));
  std::vector<Vec3> vertices = placed(read.vertices, options.placement);

  if (!read.triangles.empty()) {
    if (!read.segments.empty())
      report.warnings.push_back(
          fmt::format("{} line segments ignored: the file also has triangles", read.segments.size()));
    return detail::from_triangles(std::move(vertices), std::move(read.triangles), options, std::move(report));
  }
  if (options.dimension == 3)
    throw GeometryError(fmt::format("{}: the file holds only line segments ({}); a 3-D target needs "
                                    "triangles, or use dimension 2 for a polyline target",
                                    source, read.segments.size()));
  return detail::polylines_from_segments(std::move(vertices), std::move(read.segments), options, std::move(report));
}

MeshSurface detail::surface_in_memory(const std::vector<Vec3>& vertices, const Triangles& triangles,
                                      const MeshOptions& options, const std::string& name) {
  check_options(options, name);
  ImportReport report;
  report.source = name;
  report.dimension = options.dimension;
  report.input_vertices = vertices.size();
  report.input_triangles = triangles.size();
  if (triangles.empty()) throw GeometryError(fmt::format("{}: no triangles", name));
  check_finite(vertices, name);
  return detail::from_triangles(placed(vertices, options.placement), triangles, options, std::move(report));
}

LoadedTarget make_mesh_target(const std::vector<Vec3>& vertices,
                              const std::vector<std::array<std::int64_t, 3>>& triangles,
                              const MeshOptions& options, const std::string& name) {
  return make_target(detail::surface_in_memory(vertices, triangles, options, name));
}

LoadedTarget make_polyline_target(const std::vector<std::vector<Vec3>>& polylines,
                                  const MeshOptions& options, const std::string& name) {
  check_options(options, name);
  ImportReport report;
  report.source = name;
  report.dimension = 2;
  std::vector<Vec3> vertices;
  Segments segments;
  for (const auto& line : polylines) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      vertices.push_back(line[i]);
      if (i > 0)
        segments.push_back({static_cast<std::int64_t>(vertices.size() - 2),
                            static_cast<std::int64_t>(vertices.size() - 1)});
    }
  }
  report.input_vertices = vertices.size();
  report.input_segments = segments.size();
  check_finite(vertices, name);
  return make_target(detail::polylines_from_segments(placed(vertices, options.placement), std::move(segments),
                                                     options, std::move(report)));
}

}  // namespace anvil::geometry
