// A read surface sent as bytes (what the other processes of a distributed run receive from
// the one that read the file) must give back the same report and a target whose every
// answer is the same bits as the one built from the file; bytes cut short or too long are
// refused, not read past.
#include "anvil/geometry/mesh_import.hpp"
#include "anvil/geometry/solid.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <random>

namespace anvil::geometry {
namespace {

const std::filesystem::path meshes = std::filesystem::path(ANVIL_SOURCE_DIR) / "meshes";

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

// Every answer of `b` equals `a`'s bit for bit at points in and around the surface's box.
void expect_same_answers(const RigidTarget& a, const RigidTarget& b, const Aabb& bounds) {
  std::mt19937_64 random(7);
  const Aabb box = bounds.inflated(0.2 * (bounds.max - bounds.min).norm());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[k] = box.min[k] + unit(random) * (box.max[k] - box.min[k]);
    if (a.dimension() == 2) x.z() = 0.0;
    const auto p = a.closest(x, 0.0), q = b.closest(x, 0.0);
    ASSERT_EQ(p.has_value(), q.has_value());
    if (!p) continue;
    ASSERT_TRUE(same_bits(p->point, q->point)) << "at query " << i;
    ASSERT_TRUE(same_bits(p->normal, q->normal)) << "at query " << i;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(p->signed_distance), std::bit_cast<std::uint64_t>(q->signed_distance));
    ASSERT_EQ(p->face, q->face);
    ASSERT_EQ(p->feature, q->feature);
  }
}

void expect_round_trip(const std::filesystem::path& file, const MeshOptions& options) {
  SCOPED_TRACE(file.string());
  const MeshSurface read = read_mesh_surface(file, options);
  const std::vector<std::byte> bytes = to_bytes(read);
  MeshSurface received = surface_from_bytes(bytes);
  EXPECT_EQ(to_bytes(received), bytes);
  EXPECT_EQ(received.report.summary(), read.report.summary());
  EXPECT_EQ(received.report.warnings, read.report.warnings);
  EXPECT_EQ(received.vertices.size(), read.vertices.size());
  const LoadedTarget from_file = load_mesh_target(file, options);
  const LoadedTarget from_bytes = make_target(std::move(received));
  EXPECT_EQ(from_bytes.target->closed(), from_file.target->closed());
  expect_same_answers(*from_file.target, *from_bytes.target, from_file.report.bounds);
}

TEST(MeshSurface, ATriangleMeshArrivesAsTheSameTarget) {
  MeshOptions o;
  o.placement.units = LengthUnit::mm;
  expect_round_trip(meshes / "wave_surface.obj", o);
  expect_round_trip(meshes / "open_sheet.obj", {});  // open: boundary edges and a warning
}

TEST(MeshSurface, ACadPartArrivesWithItsTessellationReport) {
  MeshOptions o;
  o.tessellation.deflection = 1e-4;
  expect_round_trip(meshes / "die.step", o);
  const MeshSurface read = read_mesh_surface(meshes / "die.step", o);
  ASSERT_TRUE(read.report.cad.has_value());
  const MeshSurface received = surface_from_bytes(to_bytes(read));
  ASSERT_TRUE(received.report.cad.has_value());
  EXPECT_EQ(received.report.cad->faces, read.report.cad->faces);
  EXPECT_EQ(received.report.cad->file_unit, read.report.cad->file_unit);
  EXPECT_EQ(received.report.cad->max_distance, read.report.cad->max_distance);
}

TEST(MeshSurface, A2DSliceArrivesAsTheSamePolylines) {
  MeshOptions o;
  o.placement.units = LengthUnit::mm;
  o.dimension = 2;
  expect_round_trip(meshes / "wave_surface.obj", o);
  MeshOptions flat;
  flat.dimension = 2;
  expect_round_trip(meshes / "v_wedge.obj", flat);
}

TEST(MeshSurface, EveryReportFieldTravels) {
  MeshSurface s;
  ImportReport& r = s.report;
  r.source = "part.stl";
  r.format = "Stereolithography";
  r.dimension = 3;
  r.input_vertices = 1, r.input_triangles = 2, r.input_segments = 3, r.merged_vertices = 4;
  r.degenerate_faces = 5, r.duplicate_faces = 6, r.non_manifold_edges = 7, r.split_vertices = 8;
  r.reoriented_faces = 9, r.boundary_edges = 10, r.self_intersections_checked = true;
  r.self_intersections = 11, r.flipped = true, r.vertices = 12, r.triangles = 13, r.segments = 14;
  r.polylines = 15, r.closed = true, r.bounds.min = Vec3(-1, -2, -3), r.bounds.max = Vec3(1, 2, 3);
  r.warnings = {"first", "", "third"};
  r.cad = CadReport{"MM", 16, 17, 18, true, 19, 0.1, 20.0, 0.05, 3, 0.07};
  s.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  s.triangles = {{0, 1, 2}};
  s.segments = {{2, 1}};
  s.segment_normals = {Vec3(0, 0, 1)};
  const MeshSurface t = surface_from_bytes(to_bytes(s));
  const ImportReport& u = t.report;
  EXPECT_EQ(u.source, r.source);
  EXPECT_EQ(u.format, r.format);
  EXPECT_EQ(u.dimension, r.dimension);
  EXPECT_EQ(u.input_vertices, 1u);
  EXPECT_EQ(u.input_triangles, 2u);
  EXPECT_EQ(u.input_segments, 3u);
  EXPECT_EQ(u.merged_vertices, 4u);
  EXPECT_EQ(u.degenerate_faces, 5u);
  EXPECT_EQ(u.duplicate_faces, 6u);
  EXPECT_EQ(u.non_manifold_edges, 7u);
  EXPECT_EQ(u.split_vertices, 8u);
  EXPECT_EQ(u.reoriented_faces, 9u);
  EXPECT_EQ(u.boundary_edges, 10u);
  EXPECT_TRUE(u.self_intersections_checked);
  EXPECT_EQ(u.self_intersections, 11u);
  EXPECT_TRUE(u.flipped);
  EXPECT_EQ(u.vertices, 12u);
  EXPECT_EQ(u.triangles, 13u);
  EXPECT_EQ(u.segments, 14u);
  EXPECT_EQ(u.polylines, 15u);
  EXPECT_TRUE(u.closed);
  EXPECT_TRUE(same_bits(u.bounds.min, r.bounds.min));
  EXPECT_TRUE(same_bits(u.bounds.max, r.bounds.max));
  EXPECT_EQ(u.warnings, r.warnings);
  ASSERT_TRUE(u.cad.has_value());
  EXPECT_EQ(u.cad->file_unit, "MM");
  EXPECT_EQ(u.cad->solids, 16u);
  EXPECT_EQ(u.cad->shells, 17u);
  EXPECT_EQ(u.cad->faces, 18u);
  EXPECT_TRUE(u.cad->sewn);
  EXPECT_EQ(u.cad->free_edges, 19u);
  EXPECT_EQ(u.cad->deflection, 0.1);
  EXPECT_EQ(u.cad->angle_degrees, 20.0);
  EXPECT_EQ(u.cad->final_deflection, 0.05);
  EXPECT_EQ(u.cad->passes, 3);
  EXPECT_EQ(u.cad->max_distance, 0.07);
  EXPECT_EQ(t.vertices.size(), 3u);
  EXPECT_TRUE(same_bits(t.vertices[1], s.vertices[1]));
  EXPECT_EQ(t.triangles, s.triangles);
  EXPECT_EQ(t.segments, s.segments);
  ASSERT_EQ(t.segment_normals.size(), 1u);
  EXPECT_TRUE(same_bits(t.segment_normals[0], s.segment_normals[0]));
  s.report.cad.reset();
  EXPECT_FALSE(surface_from_bytes(to_bytes(s)).report.cad.has_value());
}

TEST(MeshSurface, BytesCutShortOrTooLongAreRefused) {
  const std::vector<std::byte> bytes = to_bytes(read_mesh_surface(meshes / "cube.obj"));
  for (const std::size_t keep : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    SCOPED_TRACE(keep);
    EXPECT_THROW(surface_from_bytes(std::span(bytes).first(keep)), GeometryError);
  }
  std::vector<std::byte> longer = bytes;
  longer.push_back(std::byte{0});
  EXPECT_THROW(surface_from_bytes(longer), GeometryError);
  // A length field that asks for more than the message holds.
  std::vector<std::byte> huge = bytes;
  std::memset(huge.data(), 0xff, 8);  // the source name's length
  EXPECT_THROW(surface_from_bytes(huge), GeometryError);
}

TEST(MeshSurface, ASolidFromTheReceivedSurfaceHasTheSameInside) {
  const Solid from_file = load_solid(meshes / "sphere.obj");
  const Solid received = make_solid(surface_from_bytes(to_bytes(read_solid_surface(meshes / "sphere.obj"))));
  ASSERT_TRUE(same_bits(received.bounds().min, from_file.bounds().min));
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(-1.2, 1.2);
  const Vec3 c = 0.5 * (from_file.bounds().min + from_file.bounds().max);
  const Vec3 half = 0.5 * (from_file.bounds().max - from_file.bounds().min);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 x = c + Vec3(unit(random) * half.x(), unit(random) * half.y(), unit(random) * half.z());
    ASSERT_EQ(received.contains(x), from_file.contains(x));
    inside += from_file.contains(x) ? 1 : 0;
  }
  EXPECT_GT(inside, 100);  // the points test both sides
  EXPECT_THROW(make_solid(read_mesh_surface(meshes / "open_sheet.obj")), GeometryError);
}

}  // namespace
}  // namespace anvil::geometry
