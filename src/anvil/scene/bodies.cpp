// A body's keys (cases/README.md, "bodies") and the particles they fill it with.
#include "anvil/bodies/particle_fill.hpp"
#include "anvil/geometry/solid.hpp"
#include "anvil/scene/parse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace anvil::scene::detail {
namespace {

using Lattice = bodies::Lattice;

// The volume (area in 2-D) of an analytic body shape; 0 for a mesh.
double shape_volume(int dim, const bodies::Shape& shape) {
  constexpr double pi = std::numbers::pi;
  return std::visit(
      overloaded{
          [&](const bodies::Box& s) {
            double v = 1;
            for (int d = 0; d < dim; ++d) v *= s.max[d] - s.min[d];
            return v;
          },
          // A disc in 3-D is refused; it estimates nothing.
          [&](const bodies::Disc& s) { return dim == 2 ? pi * s.radius * s.radius : 0.0; },
          [&](const bodies::Cylinder& s) { return pi * s.radius * s.radius * (dim == 3 ? s.length : 1.0); },
          [](const bodies::Sphere& s) { return 4.0 / 3.0 * pi * s.radius * s.radius * s.radius; },
          [](const bodies::Mesh&) { return 0.0; },
      },
      shape);
}

std::string too_many_particles(double estimate, double limit) {
  return fmt::format("the body would have about {:.3g} particles, more than the limit of {:.3g}; "
                     "check the spacing and its unit (units: m or mm), or make it larger",
                     estimate, limit);
}

// Volume over spacing^dimension; 0 for a mesh (known only once it is read) or a shape
// whose numbers were already reported as bad.
double estimated_particles(int dim, const BodySpec& b) {
  if (!(b.spacing > 0)) return 0;
  return shape_volume(dim, b.shape) / std::pow(b.spacing, dim);
}

// A mesh body's particles at most: its bounding box's lattice.
double bounding_box_particles(const geometry::Aabb& box, double spacing) {
  return (box.max - box.min).prod() / std::pow(spacing, 3);
}

// What refuses the rings lattice for a shape; none for a disc or cylinder.
const char* rings_refused(const bodies::Shape& shape) {
  return std::visit(overloaded{
                        [](const bodies::Box&) -> const char* { return "rings need a round shape (disc or cylinder)"; },
                        [](const bodies::Disc&) -> const char* { return nullptr; },
                        [](const bodies::Cylinder&) -> const char* { return nullptr; },
                        [](const auto& /*sphere or mesh*/) -> const char* {
                          return "rings fill discs and cylinders; use cartesian for a sphere";
                        },
                    },
                    shape);
}

}  // namespace

BodySpec parse_body(const SceneContext& c, const std::string& name, MapReader& b,
                    const std::vector<std::string>& materials, const Overrides& overrides) {
  BodySpec body;
  body.name = name;
  body.mark = b.mark();
  const std::string material = b.text(
      "material", materials.empty() ? std::string("the name of a material of the scene's materials section")
                                    : fmt::format("one of the scene's materials ({})", fmt::join(materials, ", ")));
  const auto it = std::find(materials.begin(), materials.end(), material);
  if (it != materials.end()) {
    body.material = static_cast<int>(it - materials.begin());
  } else if (!material.empty()) {  // "" is reported by text()
    std::string message = fmt::format("no material named '{}'", material);
    if (auto guess = did_you_mean(material, materials)) message += fmt::format(" (did you mean '{}'?)", *guess);
    c.diag.error(b.mark(), b.path() + ".material", message);
  }
  body.spacing = b.number("spacing", Range::positive(), "scene length units") * c.length;
  if (overrides.spacing_factor != 1.0) {
    body.spacing *= overrides.spacing_factor;
    c.resolved["bodies"][name]["spacing"] = body.spacing / c.length;
  }
  body.h_over_spacing = b.number("h_over_spacing", 1.5, {0.5, 4.0});
  body.lattice = b.choice("lattice", {"cartesian", "rings"}, "cartesian") == "rings" ? Lattice::rings
                                                                                      : Lattice::cartesian;
  body.velocity = b.vector("velocity", c.dim, Vec3::Zero());

  MapReader keys = b.map("shape");
  if (std::optional<bodies::Shape> shape = choose_type<bodies::Shape>(keys)) {
    const auto refuse = [&](const char* message) { c.diag.error(keys.mark(), keys.path() + ".type", message); };
    std::visit(overloaded{
                   [&](bodies::Box& s) {
                     s.min = c.point(keys, "min");
                     s.max = c.point(keys, "max");
                     for (int d = 0; d < c.dim; ++d)
                       if (!(s.max[d] > s.min[d])) {
                         c.diag.error(keys.mark(), keys.path() + ".max",
                                      fmt::format("must exceed min in every direction, but {}: max {} <= min {}",
                                                  "xyz"[d], s.max[d] / c.length, s.min[d] / c.length));
                         break;
                       }
                   },
                   [&](bodies::Disc& s) {
                     parse_round(c, keys, s);
                     if (c.dim == 3) refuse("a disc is 2-D; use a cylinder or sphere in 3-D");
                   },
                   [&](bodies::Cylinder& s) {
                     parse_round(c, keys, s);
                     s.length = keys.number("length", Range::positive()) * c.length;
                     if (c.dim == 2) refuse("a cylinder needs dimension 3; use a disc in 2-D");
                   },
                   [&](bodies::Sphere& s) {
                     parse_round(c, keys, s);
                     if (c.dim == 2) refuse("a sphere needs dimension 3; use a disc in 2-D");
                   },
                   [&](bodies::Mesh& s) {
                     s.mesh = parse_mesh(c, keys, body.spacing);
                     if (c.dim == 2) refuse("a body filled from a mesh needs dimension 3 (a closed 3-D surface)");
                     s.mesh.options.dimension = 3;
                   },
               },
               *shape);
    body.shape = std::move(*shape);
    const double estimate = estimated_particles(c.dim, body);
    if (estimate > overrides.max_particles)
      c.diag.error(b.mark(), b.path() + ".spacing", too_many_particles(estimate, overrides.max_particles));
    if (body.lattice == Lattice::rings)
      if (const char* refused = rings_refused(body.shape)) c.diag.error(b.mark(), b.path() + ".lattice", refused);
    keys.finish();
  }
  b.finish();
  return body;
}

BodyParticles build_body(int dim, const BodySpec& b, double max_particles, std::vector<std::string>& reports) {
  const bool rings = b.lattice == Lattice::rings;
  std::string what(type_name(b.shape));
  ParticleCloud cloud = std::visit(
      overloaded{
          [&](const bodies::Box& s) { return fill_box(dim, s.min, s.max, b.spacing); },
          [&](const bodies::Disc& s) {
            return rings ? fill_rings(dim, s.center, s.radius, b.spacing) : fill_disc(dim, s.center, s.radius, b.spacing);
          },
          [&](const bodies::Cylinder& s) {
            return rings ? fill_rings(dim, s.center, s.radius, b.spacing, s.length)
                         : fill_disc(dim, s.center, s.radius, b.spacing, s.length);
          },
          [&](const bodies::Sphere& s) { return fill_sphere(s.center, s.radius, b.spacing); },
          [&](const bodies::Mesh& s) {
            const geometry::Solid solid = read_solid(s.mesh);
            const double estimate = bounding_box_particles(solid.bounds(), b.spacing);
            if (estimate > max_particles) throw std::invalid_argument(too_many_particles(estimate, max_particles));
            what = "mesh " + s.mesh.file.string();
            return fill_inside(dim, solid.bounds().min, solid.bounds().max, b.spacing,
                               [&solid](const Vec3& x) { return solid.contains(x); });
          },
      },
      b.shape);
  BodyParticles out;
  out.name = b.name;
  out.material = b.material;
  out.spacing = b.spacing;
  out.h_over_spacing = b.h_over_spacing;
  out.positions = std::move(cloud.positions);
  out.volumes = std::move(cloud.volumes);
  out.velocity = b.velocity;
  std::string report = fmt::format("body '{}': {}, {} particles at spacing {:.6g} m", b.name, what,
                                    out.positions.size(), b.spacing);
  // The particles' volume against the shape's: a Cartesian lattice cut by a round shape
  // holds a few per cent more or less than it (a cylinder 8 spacings in radius: +3.4 %), and
  // with it the body's mass, momentum and energy.
  if (const double exact = shape_volume(dim, b.shape); exact > 0) {
    double sum = 0;
    for (double v : out.volumes) sum += v;
    double off = sum / exact - 1;
    if (std::abs(off) < 5e-5) off = 0;  // round-off, not a lattice error
    report += fmt::format("\n    {} {:.6g} m{}, {:+.2f} % of the {}'s", dim == 2 ? "area" : "volume",
                          sum, dim == 2 ? "^2" : "^3", 100 * off, type_name(b.shape));
    if (std::abs(off) > 0.01) {
      report += fmt::format(": the mass is off as much; a finer spacing{} brings it closer",
                            rings_refused(b.shape) ? "" : " or `lattice: rings` (exact area per ring)");
    }
  }
  reports.push_back(report);
  return out;
}

ScenePlan::Body plan_body(int dim, const BodySpec& b) {
  ScenePlan::Body body{b.name, estimated_particles(dim, b), false, b.spacing, 0};
  std::visit(overloaded{
                 [&](const bodies::Box& s) { body.thinnest = (s.max - s.min).head(dim).minCoeff(); },
                 [&](const bodies::Cylinder& s) {
                   body.thinnest = dim == 3 ? std::min(2 * s.radius, s.length) : 2 * s.radius;
                 },
                 [&](const bodies::Mesh& s) {
                   body.mesh = true;
                   const geometry::Aabb box = read_solid(s.mesh).bounds();
                   body.particles = bounding_box_particles(box, b.spacing);
                   body.thinnest = (box.max - box.min).minCoeff();
                 },
                 [&](const auto& disc_or_sphere) { body.thinnest = 2 * disc_or_sphere.radius; },
             },
             b.shape);
  return body;
}

}  // namespace anvil::scene::detail
