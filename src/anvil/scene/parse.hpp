#pragma once
// The scene reader's parts, shared by its files and not part of its interface (scene.hpp).
// Phase 1 reads a scene's keys into specs (materials.cpp, bodies.cpp, targets.cpp, put
// together by scene.cpp's Parser) and allocates nothing big; phase 2 builds particles and
// targets from the specs of a scene that was read without a problem.
//
// A choice among shapes (or motions, or queries) is a std::variant of one struct per
// choice, each naming its `type:` key: the parser makes the alternative the scene names
// and everything after it visits, so no choice is compared by name twice.

#include "anvil/config.hpp"
#include "anvil/geometry/analytic.hpp"
#include "anvil/geometry/distance_grid.hpp"
#include "anvil/geometry/mesh_import.hpp"
#include "anvil/geometry/solid.hpp"
#include "anvil/scene/scene.hpp"
#include "anvil/scene/strict_yaml.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace anvil::scene::detail {

template <class... F>
struct overloaded : F... {
  using F::operator()...;
};
// Spelled out: GCC deduces an aggregate's template arguments from its braces (C++20), but
// Clang 14 (the fuzz build's compiler) does not.
template <class... F>
overloaded(F...) -> overloaded<F...>;

// The `type:` names of a variant's alternatives, in order, and the alternative of a name.
template <class Variant>
struct Alternatives;
template <class... T>
struct Alternatives<std::variant<T...>> {
  static std::vector<std::string> names() { return {std::string(T::type)...}; }
  static std::optional<std::variant<T...>> named(std::string_view name) {
    std::optional<std::variant<T...>> v;
    (void)((T::type == name && (v = T{}, true)) || ...);
    return v;
  }
};

// The alternative named by `r`'s type key (fallback when it is absent); none when the type
// is missing or not one of them, which `r` has reported.
template <class Variant>
std::optional<Variant> choose_type(MapReader& r, const std::string& fallback = {}) {
  return Alternatives<Variant>::named(r.choice("type", Alternatives<Variant>::names(), fallback));
}

template <class Variant>
std::string_view type_name(const Variant& v) {
  return std::visit([](const auto& alternative) { return alternative.type; }, v);
}

// What every part of a scene is read with. Lengths are in metres once read: `length` is
// the scene's unit (m or mm) in metres.
struct SceneContext {
  const std::filesystem::path& file;
  Diagnostics& diag;
  YAML::Node& resolved;
  int dim = 3;
  double length = 1.0;

  Vec3 point(MapReader& r, const std::string& key) const;
  Vec3 nonzero(MapReader& r, const std::string& key, int size) const;
  // A file named relative to the scene file's folder, which must exist.
  std::filesystem::path existing_file(MapReader& r, const std::string& key, std::string_view what) const;
};

// A mesh file, resolved against the scene's folder, with its placement.
struct MeshSpec {
  std::filesystem::path file;
  geometry::MeshOptions options;
};

// A disc, sphere, cylinder or trough: a centre (or axis point) and a radius.
struct Round {
  Vec3 center = Vec3::Zero();
  double radius = 0;
};
void parse_round(const SceneContext& c, MapReader& shape, Round& round);

// `spacing`: the particle spacing the surface is resolved for (a STEP or IGES part's
// default tessellation deflection is a twentieth of it).
MeshSpec parse_mesh(const SceneContext& c, MapReader& shape, double spacing);

// The file read, placed, cleaned and checked once: by rank 0 of a distributed run, whose
// other ranks receive the surface (and an error's message) from it. A solid's surface is
// checked as a volume to fill needs.
geometry::MeshSurface read_surface(const MeshSpec& mesh);
geometry::Solid read_solid(const MeshSpec& mesh);

// ---- materials.cpp ----------------------------------------------------------------------

Material parse_material(const SceneContext& c, const std::string& name, MapReader& m);

// ---- bodies.cpp -------------------------------------------------------------------------

// A body's shape and lattice.
namespace bodies {

struct Box {
  static constexpr std::string_view type = "box";
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
};
struct Disc : Round {
  static constexpr std::string_view type = "disc";
};
struct Cylinder : Round {  // along z
  static constexpr std::string_view type = "cylinder";
  double length = 0;
};
struct Sphere : Round {
  static constexpr std::string_view type = "sphere";
};
struct Mesh {  // the inside of a closed surface
  static constexpr std::string_view type = "mesh";
  MeshSpec mesh;
};
using Shape = std::variant<Box, Disc, Cylinder, Sphere, Mesh>;
enum class Lattice { cartesian, rings };

}  // namespace bodies

struct BodySpec {
  std::string name;
  YAML::Mark mark;
  int material = -1;
  bodies::Shape shape;
  bodies::Lattice lattice = bodies::Lattice::cartesian;
  double spacing = 0, h_over_spacing = 1.5;
  Vec3 velocity = Vec3::Zero();
};

// `materials`: the scene's material names, in order.
BodySpec parse_body(const SceneContext& c, const std::string& name, MapReader& b,
                    const std::vector<std::string>& materials, const Overrides& overrides);
BodyParticles build_body(int dim, const BodySpec& b, double max_particles, std::vector<std::string>& reports);
// What a body will hold, without placing a particle (a mesh is read for its bounds: throws
// as build_body does for a mesh that cannot be read).
ScenePlan::Body plan_body(int dim, const BodySpec& b);

// ---- targets.cpp ------------------------------------------------------------------------

// A target's shape, its motion and how its distance is queried.
namespace targets {

struct Plane {
  static constexpr std::string_view type = "plane";
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitY();
};
struct Mesh {
  static constexpr std::string_view type = "mesh";
  MeshSpec mesh;
};
struct Sphere : Round {
  static constexpr std::string_view type = "sphere";
};
struct Cylinder {  // infinitely long
  static constexpr std::string_view type = "cylinder";
  Vec3 axis_point = Vec3::Zero(), axis = Vec3::UnitY();
  double radius = 0;
};
struct Wave {
  static constexpr std::string_view type = "wave";
  geometry::WaveSurface wave;
};
struct VWedge {
  static constexpr std::string_view type = "v_wedge";
  Vec3 vertex = Vec3::Zero();
  double half_opening = 0;  // radians
};
struct HalfCircleTrough : Round {
  static constexpr std::string_view type = "half_circle_trough";
};
using Shape = std::variant<Plane, Mesh, Sphere, Cylinder, Wave, VWedge, HalfCircleTrough>;

struct Static {
  static constexpr std::string_view type = "static";
};
struct Velocity {
  static constexpr std::string_view type = "velocity";
  Vec3 velocity = Vec3::Zero();
};
struct Rotation {
  static constexpr std::string_view type = "rotation";
  Vec3 point = Vec3::Zero(), axis = Vec3::UnitZ();
  double angular_speed = 0;
};
struct Table {
  static constexpr std::string_view type = "table";
  std::filesystem::path file;
};
using Motion = std::variant<Static, Velocity, Rotation, Table>;

struct Exact {
  static constexpr std::string_view type = "exact";
};
struct DistanceGrid {
  static constexpr std::string_view type = "distance_grid";
  geometry::DistanceGridOptions grid;
};
using Query = std::variant<Exact, DistanceGrid>;

}  // namespace targets

struct TargetSpec {
  std::string name;
  YAML::Mark mark;
  targets::Shape shape;
  targets::Motion motion;
  targets::Query query;
};

// `smallest_spacing`: the bodies' finest particle spacing, which a mesh is resolved for.
TargetSpec parse_target(const SceneContext& c, const std::string& name, MapReader& t, double smallest_spacing);
// `faster`: the tool-speed scale, by which the target's motion is played faster.
Target build_target(int dim, const TargetSpec& t, double faster, std::vector<std::string>& reports);

// How a body starts against a target: the particles nearer the surface than their radius R
// (delta = R - distance > 0, eq (26)), which the depth term of (24) meets with a spring of
// stiffness depth_factor E A / h0 from t = 0. Penalised, they are pushed out with the
// spring's energy, 1/2 k delta^2 each (the body is thrown off the tool it was placed on);
// allowed (contact.initial_penetration: allow, the default), that depth is left alone.
// Particles more than R behind the surface are inside the rigid solid (or behind an open
// sheet meshed the other way round). The depth bound is where contact looks (R + 4h, as the
// contact pass); an open sheet has a side only over its faces.
struct StartAgainstTarget {
  std::size_t behind = 0;   // more than R behind the surface
  Vec3 first_behind = Vec3::Zero();
  double first_behind_depth = 0;
  std::size_t overlapping = 0;  // 0 < delta <= 2R: within their radius of the surface
  double deepest = 0;           // the largest delta of those, m
  double spring_energy = 0;     // sum of 1/2 k delta^2 over them, J (per unit depth in 2-D)
};

StartAgainstTarget examine_start(int dim, const Target& target, const BodyParticles& body,
                                 const Material& material, double depth_factor);
std::string starts_behind(const Target& target, const BodyParticles& body, const StartAgainstTarget& start);
double kinetic_energy(const BodyParticles& body, const Material& material);
// What the scene is told about a body placed within its particle radius of a target: with
// `allow` the depth it starts at; with `penalise`, a warning when the springs would give the
// body more than 1 % of its kinetic energy (all of it counts for a body at rest).
std::string overlap_report(int dim, const Target& target, const BodyParticles& body, const StartAgainstTarget& start,
                           bool allowed, double kinetic);

}  // namespace anvil::scene::detail
