#include "anvil/scene/parse.hpp"

#include "anvil/parallel/comm.hpp"

#include <Eigen/Geometry>

#include <fmt/format.h>

#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <system_error>

namespace anvil::scene::detail {

Vec3 SceneContext::point(MapReader& r, const std::string& key) const { return r.vector(key, dim) * length; }

Vec3 SceneContext::nonzero(MapReader& r, const std::string& key, int size) const {
  const Vec3 v = r.vector(key, size);
  if (r.has(key) && !(v.norm() > 0)) diag.error(r.mark(), r.path() + "." + key, "must be a non-zero vector");
  return v;
}

std::filesystem::path SceneContext::existing_file(MapReader& r, const std::string& key, std::string_view what) const {
  const std::string name = r.text(key, what);
  if (name.empty()) return {};  // reported by text()
  const std::filesystem::path path = file.parent_path() / name;
  // A path the system refuses (a name longer than it allows, a folder it may not enter) is
  // reported with the system's reason, a missing file without one.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    const bool refused = ec && ec != std::errc::no_such_file_or_directory;
    diag.error(r.mark(), r.path() + "." + key,
               fmt::format("no file '{}'{} (give {}; paths are relative to the scene file's folder)",
                           path.string(), refused ? ": " + ec.message() : std::string(), what));
  }
  return path;
}

namespace {

// The surfaces read while a MeshReuse lives, by file, options and use (target or solid).
// The key holds nothing a rank could see differently (no file time), so that every rank
// finds or misses alike and joins the same reads.
std::optional<std::map<std::string, geometry::MeshSurface>> reused;

// Every field of MeshOptions, the numbers exactly (hexadecimal).
std::string reuse_key(const MeshSpec& mesh, bool solid) {
  const geometry::MeshOptions& o = mesh.options;
  const geometry::Placement& p = o.placement;
  std::string key = fmt::format("{}\n{} {} {:a} {:a} {}", mesh.file.string(), solid, static_cast<int>(p.units),
                                p.scale, o.tessellation.deflection, o.tessellation.angle_degrees);
  for (int k = 0; k < 9; ++k) key += fmt::format(" {:a}", p.rotation(k));
  for (int k = 0; k < 3; ++k) key += fmt::format(" {:a}", p.translation(k));
  return key + fmt::format(" {} {} {}", o.flip_normals, o.dimension, o.check_self_intersections);
}

geometry::MeshSurface read_once(const MeshSpec& mesh, bool solid,
                                const std::function<geometry::MeshSurface()>& read) {
  const std::string key = reused ? reuse_key(mesh, solid) : std::string();
  if (reused)
    if (const auto found = reused->find(key); found != reused->end()) return found->second;
  const parallel::Comm& comm = parallel::world();
  geometry::MeshSurface surface =
      comm.distributed()
          ? geometry::surface_from_bytes(parallel::read_on_root(comm, [&] { return geometry::to_bytes(read()); }))
          : read();
  if (reused) reused->emplace(key, surface);
  return surface;
}

}  // namespace

geometry::MeshSurface read_surface(const MeshSpec& mesh) {
  return read_once(mesh, false, [&] { return geometry::read_mesh_surface(mesh.file, mesh.options); });
}

geometry::Solid read_solid(const MeshSpec& mesh) {
  return geometry::make_solid(
      read_once(mesh, true, [&] { return geometry::read_solid_surface(mesh.file, mesh.options); }));
}

void parse_round(const SceneContext& c, MapReader& shape, Round& round) {
  round.center = c.point(shape, "center");
  round.radius = shape.number("radius", Range::positive()) * c.length;
}

MeshSpec parse_mesh(const SceneContext& c, MapReader& shape, double spacing) {
  MeshSpec mesh;
  mesh.file = c.existing_file(shape, "file", "a mesh file: STL, OBJ, PLY, OFF, glTF 2; or a STEP or IGES part");
  geometry::MeshOptions& o = mesh.options;
  o.dimension = c.dim;
  const bool cad = geometry::is_cad_file(mesh.file);
  const std::vector<std::string> unit_names = {"m", "cm", "mm", "in"};
  if (!cad) {
    const std::string units = shape.choice("units", unit_names, c.length == 1.0 ? "m" : "mm");
    if (!units.empty()) o.placement.units = geometry::parse_length_unit(units);
  } else if (shape.has("units")) {
    shape.choice("units", unit_names, "m");  // a known key, refused for this file
    c.diag.error(shape.mark(), shape.path() + ".units",
                 "a STEP or IGES file states its own length unit, which is read from it: remove units "
                 "(scale still applies)");
  }
  MapReader tessellation = shape.map("tessellation");
  if (cad) {
    o.tessellation.deflection =
        tessellation.number("deflection", spacing / 20 / c.length, Range::positive(), "scene length units") *
        c.length;
    o.tessellation.angle_degrees =
        tessellation.number("angle", o.tessellation.angle_degrees, {0.0, 90.0, true, false}, "degrees");
    tessellation.finish();
  } else if (tessellation.present()) {
    c.diag.error(tessellation.mark(), tessellation.path(),
                 "tessellation is for STEP and IGES parts; this mesh file is already triangles");
  }
  o.placement.scale = shape.number("scale", 1.0, Range::positive());
  const Vec3 axis = shape.vector("rotation_axis", 3, Vec3::UnitZ());
  const double degrees = shape.number("rotation_degrees", 0.0, Range::any(), "degrees");
  if (!(axis.norm() > 0))
    c.diag.error(shape.mark(), shape.path() + ".rotation_axis", "must be a non-zero vector");
  else
    o.placement.rotation =
        Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, axis.normalized()).toRotationMatrix();
  o.placement.translation = shape.vector("translation", 3, Vec3::Zero()) * c.length;
  o.flip_normals = shape.flag("flip", false);
  return mesh;
}

}  // namespace anvil::scene::detail

namespace anvil::scene {

MeshReuse::MeshReuse() {
  if (detail::reused) throw std::logic_error("MeshReuse: one at a time");
  detail::reused.emplace();
}

MeshReuse::~MeshReuse() { detail::reused.reset(); }

}  // namespace anvil::scene
