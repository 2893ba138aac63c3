#pragma once
// Rigid targets from CAD meshes. A file is read with assimp (STL ASCII and binary, OBJ, PLY,
// OFF, glTF 2 and whatever else assimp reads), or a STEP or IGES B-rep is read and tessellated
// with OpenCASCADE (cad_import.cpp), then placed (units, scale, rotation, translation),
// cleaned and checked with CGAL's Polygon_mesh_processing, and turned into a target that
// answers closest-point queries from an AABB tree built once. In 2-D the mesh is sliced by
// the plane z = 0 (or a polyline file is read) and the target is a set of polylines.
//
// Cleaning is reported, never silent: what was found and fixed comes back with counts in
// an ImportReport. What cannot be used (no file, an unsupported or unreadable format, no
// triangles, NaN or Inf coordinates) throws GeometryError naming the file, the problem and
// what to do.

#include "anvil/geometry/target.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace anvil::geometry {

enum class LengthUnit { m, cm, mm, in };
// Metres per unit.
double metres_per(LengthUnit unit);
// "m", "cm", "mm", "in" (also "inch"); throws GeometryError for anything else.
LengthUnit parse_length_unit(std::string_view name);
const char* to_string(LengthUnit unit);

// Where the file's coordinates go in the scene:
//   x_scene = rotation * (metres_per(units) * scale * x_file) + translation   (metres)
struct Placement {
  LengthUnit units = LengthUnit::m;
  double scale = 1.0;
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();

  Vec3 apply(const Vec3& x_file) const {
    return rotation * (metres_per(units) * scale * x_file) + translation;
  }
};

// How a STEP or IGES B-rep becomes triangles (OCCT's BRepMesh_IncrementalMesh).
struct Tessellation {
  // The largest distance allowed between the triangles and the B-rep, metres in the scene
  // (after the placement's scale). 0: 1/1000 of the part's bounding-box diagonal. The
  // mesher treats it as a target, not a bound: the distance is measured after meshing and
  // the part meshed again, finer, while it is exceeded (ImportReport::cad).
  double deflection = 0.0;
  // The largest angle between the normals at the two ends of a triangle edge, degrees:
  // what keeps small fillets round when the deflection alone would cut them with one chord.
  double angle_degrees = 20.0;
};

struct MeshOptions {
  // For STEP and IGES files, which state their length unit, `units` must stay m (the
  // reader converts the file's unit to metres); scale, rotation and translation apply.
  Placement placement;
  // Open surfaces take their outward side from the face orientation; closed ones are
  // oriented to bound their volume. This turns the result inside out (a die face meshed
  // the other way round, or a body that sits inside a closed shell).
  bool flip_normals = false;
  // 3: the triangle surface. 2: its slice by z = 0 (after placement), or the polylines of a
  // file that holds line elements only.
  int dimension = 3;
  // Self-intersection detection costs O(n log n) at import; large meshes known to be
  // clean may skip it (the report then says "not checked").
  bool check_self_intersections = true;
  Tessellation tessellation;  // STEP and IGES files only
};

// What the CAD reader found and how the B-rep was tessellated (STEP and IGES files).
struct CadReport {
  std::string file_unit;           // the length unit the file states, as it names it ("MM", "INCH", ...)
  std::size_t solids = 0;
  std::size_t shells = 0;
  std::size_t faces = 0;
  bool sewn = false;               // no solid in the file: its faces were sewn at the deflection
  std::size_t free_edges = 0;      // edges on one face only after sewing (0 for closed solids)
  double deflection = 0.0;         // asked for, metres in the scene
  double angle_degrees = 0.0;
  double final_deflection = 0.0;   // given to the mesher in the last pass, metres
  int passes = 0;                  // meshing passes until the distance was within the deflection
  // The largest distance from the triangles to the B-rep, metres: each triangle's centroid
  // and edge midpoints projected onto its face's surface (ShapeAnalysis_Surface). The
  // triangles' corners lie on the surface.
  double max_distance = 0.0;
};

// What an import found and did. Counts refer to the file's triangles (or segments).
struct ImportReport {
  std::string source;  // file path, or the name given to an in-memory mesh
  std::string format;  // assimp's name for the format ("" for in-memory meshes)
  int dimension = 3;

  std::size_t input_vertices = 0;
  std::size_t input_triangles = 0;
  std::size_t input_segments = 0;  // line elements in the file

  std::size_t merged_vertices = 0;       // exact duplicates welded together
  std::size_t degenerate_faces = 0;      // zero-area triangles (or zero-length segments) dropped
  std::size_t duplicate_faces = 0;       // faces repeating another's three vertices, dropped
  std::size_t non_manifold_edges = 0;    // edges shared by more than two faces
  std::size_t split_vertices = 0;        // vertices duplicated to make the mesh manifold
  std::size_t reoriented_faces = 0;      // faces flipped to agree with their neighbours / bound a volume
  std::size_t boundary_edges = 0;        // edges with one face (0 for a closed surface)
  bool self_intersections_checked = false;
  std::size_t self_intersections = 0;    // pairs of faces that intersect
  bool flipped = false;                  // MeshOptions::flip_normals applied
  std::optional<CadReport> cad;          // STEP and IGES files

  // The surface as used by the target.
  std::size_t vertices = 0;
  std::size_t triangles = 0;  // 3-D
  std::size_t segments = 0;   // 2-D
  std::size_t polylines = 0;  // 2-D
  bool closed = false;        // 3-D: no boundary edge; 2-D: every polyline is a loop
  Aabb bounds;                // in the scene frame (after placement), metres

  std::vector<std::string> warnings;

  // Several lines for people: what was read, fixed, found, and the bounds.
  std::string summary() const;
};

struct LoadedTarget {
  std::unique_ptr<RigidTarget> target;
  ImportReport report;
};

// A surface read, placed, cleaned and checked (in 2-D: sliced or welded into polylines),
// before its query structure is built. One process of a distributed run reads the file; the
// others receive these bytes (to_bytes, surface_from_bytes) and build the same target, bit
// for bit.
struct MeshSurface {
  ImportReport report;  // report.dimension says which of the cells below are filled
  std::vector<Vec3> vertices;
  std::vector<std::array<std::int64_t, 3>> triangles;  // 3-D
  std::vector<std::array<std::int64_t, 2>> segments;   // 2-D
  std::vector<Vec3> segment_normals;                    // 2-D: the outward unit normal of each segment
};

std::vector<std::byte> to_bytes(const MeshSurface& surface);
// Throws GeometryError when the bytes are not a whole surface (cut short, or trailing).
MeshSurface surface_from_bytes(std::span<const std::byte> bytes);

// True for the files read as CAD B-reps through OpenCASCADE: .step, .stp, .iges, .igs (any case).
bool is_cad_file(const std::filesystem::path& path);

// Reads, places, cleans and checks a mesh file (or a STEP/IGES file: .step, .stp, .iges,
// .igs) and builds its query structure: make_target(read_mesh_surface(path, options)).
LoadedTarget load_mesh_target(const std::filesystem::path& path, const MeshOptions& options = {});
MeshSurface read_mesh_surface(const std::filesystem::path& path, const MeshOptions& options = {});
// The target on a surface: its AABB tree and the normals of its faces, edges and vertices.
LoadedTarget make_target(MeshSurface surface);

// The same from triangles in memory (coordinates in the units of options.placement).
// Meshes made by code (benchmarks, tests, generated tools) take this door.
LoadedTarget make_mesh_target(const std::vector<Vec3>& vertices,
                              const std::vector<std::array<std::int64_t, 3>>& triangles,
                              const MeshOptions& options = {},
                              const std::string& name = "<triangles in memory>");

// A 2-D target from polylines in z = 0 (coordinates in the units of options.placement).
// The outward side of a segment is on the right of its direction of travel, so a
// counter-clockwise loop has its outward side outside (options.flip_normals turns that).
// A polyline whose last point equals its first is a loop.
LoadedTarget make_polyline_target(const std::vector<std::vector<Vec3>>& polylines,
                                  const MeshOptions& options = {},
                                  const std::string& name = "<polylines in memory>");

}  // namespace anvil::geometry
