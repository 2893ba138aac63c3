// A target's keys (cases/README.md, "targets"), the rigid surface and motion they build,
// and how the bodies start against it.
#include "anvil/geometry/motion.hpp"
#include "anvil/geometry/target.hpp"
#include "anvil/scene/parse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

namespace anvil::scene::detail {
namespace {

std::shared_ptr<geometry::RigidTarget> build_surface(int dim, const targets::Shape& shape, std::string& what) {
  namespace g = geometry;
  what = type_name(shape);
  return std::visit(overloaded{
                        [&](const targets::Plane& s) { return g::make_plane(dim, s.point, s.normal); },
                        [&](const targets::Mesh& s) {
                          g::LoadedTarget loaded = g::make_target(read_surface(s.mesh));
                          what = loaded.report.summary();
                          return std::move(loaded.target);
                        },
                        [&](const targets::Sphere& s) { return g::make_sphere(dim, s.center, s.radius); },
                        [&](const targets::Cylinder& s) {
                          return g::make_cylinder(dim, s.axis_point, s.axis, s.radius);
                        },
                        [&](const targets::Wave& s) { return g::make_wave_surface(dim, s.wave); },
                        [&](const targets::VWedge& s) { return g::make_v_wedge(dim, s.vertex, s.half_opening); },
                        [&](const targets::HalfCircleTrough& s) {
                          return g::make_half_circle_trough(dim, s.center, s.radius);
                        },
                    },
                    shape);
}

std::shared_ptr<const geometry::Motion> build_motion(const targets::Motion& motion) {
  namespace g = geometry;
  return std::visit(overloaded{
                        [](const targets::Static&) { return g::make_static_motion(); },
                        [](const targets::Velocity& m) { return g::make_constant_velocity(m.velocity); },
                        [](const targets::Rotation& m) { return g::make_rotation(m.point, m.axis, m.angular_speed); },
                        [](const targets::Table& m) { return g::load_displacement_table(m.file); },
                    },
                    motion);
}

}  // namespace

TargetSpec parse_target(const SceneContext& c, const std::string& name, MapReader& t, double smallest_spacing) {
  TargetSpec target;
  target.name = name;
  target.mark = t.mark();
  MapReader keys = t.map("shape");
  if (std::optional<targets::Shape> shape = choose_type<targets::Shape>(keys)) {
    std::visit(overloaded{
                   [&](targets::Plane& s) {
                     s.point = c.point(keys, "point");
                     s.normal = c.nonzero(keys, "normal", c.dim);
                   },
                   [&](targets::Mesh& s) { s.mesh = parse_mesh(c, keys, smallest_spacing); },
                   [&](targets::Cylinder& s) {
                     s.axis_point = keys.vector("axis_point", 3) * c.length;
                     s.axis = c.nonzero(keys, "axis", 3);
                     s.radius = keys.number("radius", Range::positive()) * c.length;
                   },
                   [&](targets::VWedge& s) {
                     s.vertex = c.point(keys, "vertex");
                     s.half_opening = keys.number("half_opening_degrees", {0.0, 90.0, true, true}, "degrees") *
                                      std::numbers::pi / 180.0;
                   },
                   [&](targets::Wave& s) {
                     geometry::WaveSurface& w = s.wave;
                     w.base = keys.number("base", 0.0, Range::any()) * c.length;
                     w.amplitude = keys.number("amplitude", Range::non_negative()) * c.length;
                     w.wavelength = keys.number("wavelength", Range::positive()) * c.length;
                     w.phase = keys.number("phase_degrees", 0.0, Range::any(), "degrees") * std::numbers::pi / 180.0;
                     w.slope = keys.number("slope", 0.0, Range::any());
                   },
                   [&](Round& sphere_or_trough) { parse_round(c, keys, sphere_or_trough); },
               },
               *shape);
    target.shape = std::move(*shape);
    keys.finish();
  }

  MapReader motion = t.map("motion");
  const std::size_t motion_errors = c.diag.count();
  std::optional<targets::Motion> moving = choose_type<targets::Motion>(motion, "static");
  const bool motion_known = c.diag.count() == motion_errors;
  if (moving) {
    std::visit(overloaded{
                   [](targets::Static&) {},
                   [&](targets::Velocity& m) { m.velocity = motion.vector("velocity", c.dim); },
                   [&](targets::Rotation& m) {
                     m.point = c.point(motion, "point");
                     m.axis = c.dim == 2 ? Vec3::UnitZ() : c.nonzero(motion, "axis", 3);
                     m.angular_speed = motion.number("angular_velocity", Range::any(), "rad/s");
                   },
                   [&](targets::Table& m) {
                     m.file = c.existing_file(motion, "file", "a CSV file of t,dx,dy[,dz] lines (s, m)");
                   },
               },
               *moving);
    target.motion = std::move(*moving);
  }
  if (motion_known) motion.finish();

  MapReader query = t.map("query");
  const std::size_t query_errors = c.diag.count();
  if (std::optional<targets::Query> chosen = choose_type<targets::Query>(query, "exact")) {
    if (auto* sampled = std::get_if<targets::DistanceGrid>(&*chosen)) {
      geometry::DistanceGridOptions& grid = sampled->grid;
      grid.spacing = query.number("spacing", Range::positive()) * c.length;
      grid.band = query.number("band", Range::positive()) * c.length;
      if (c.diag.count() == query_errors && grid.band < grid.spacing)
        c.diag.error(query.mark(), query.path() + ".band",
                     "must be at least one grid spacing: a contact needs samples on both sides "
                     "of the surface (a band of 3-5 spacings is typical)");
    }
    target.query = std::move(*chosen);
  }
  if (c.diag.count() == query_errors) query.finish();
  t.finish();
  return target;
}

Target build_target(int dim, const TargetSpec& t, double faster, std::vector<std::string>& reports) {
  std::string what;
  std::shared_ptr<geometry::RigidTarget> surface = build_surface(dim, t.shape, what);
  if (const auto* sampled = std::get_if<targets::DistanceGrid>(&t.query)) {
    // Sampled in the body frame, before the motion is given (to the grid, not the exact target).
    const geometry::DistanceGridOptions& options = sampled->grid;
    geometry::DistanceGridReport grid;
    surface = geometry::make_distance_grid_target(std::move(surface), options, &grid);
    what += fmt::format("\ndistance grid: spacing {:.3g} m, band {:.3g} m, {} blocks, {:.1f} MB, "
                        "sampled in {:.2f} s", options.spacing, options.band, grid.blocks,
                        static_cast<double>(grid.bytes) / 1e6, grid.build_seconds);
  }
  std::shared_ptr<const geometry::Motion> motion = build_motion(t.motion);
  if (faster != 1.0) motion = geometry::make_faster(std::move(motion), faster);
  surface->set_motion(std::move(motion));
  // Multi-line import reports are indented under their target.
  std::string indented;
  for (char c : what) indented += c == '\n' ? std::string("\n    ") : std::string(1, c);
  while (!indented.empty() && (indented.back() == ' ' || indented.back() == '\n')) indented.pop_back();
  reports.push_back(fmt::format("target '{}' ({}, motion {}): {}", t.name, type_name(t.shape), type_name(t.motion),
                                indented));
  return Target{t.name, std::move(surface)};
}

StartAgainstTarget examine_start(int dim, const Target& target, const BodyParticles& body,
                                 const Material& material, double depth_factor) {
  const double R = 0.5 * body.spacing;
  const double h0 = body.h_over_spacing * body.spacing;
  const double reach = contact_reach(R, h0);
  const double area = dim == 2 ? body.spacing : body.spacing * body.spacing;
  const double k = depth_factor * youngs_modulus(material) * area / h0;
  const bool closed = target.surface->closed();
  StartAgainstTarget start;
  for (const Vec3& x : body.positions) {
    const auto hit = target.surface->closest(x, 0.0, reach);
    if (!hit) continue;
    if (hit->signed_distance < -R) {
      if (!closed && hit->feature != geometry::Feature::face) continue;  // beside the sheet
      if (start.behind++ == 0) start.first_behind = x, start.first_behind_depth = -hit->signed_distance;
      continue;
    }
    const double delta = R - (x - hit->point).dot(hit->normal);  // as the contact pass has it
    if (delta <= 0.0) continue;
    ++start.overlapping;
    start.deepest = std::max(start.deepest, delta);
    start.spring_energy += 0.5 * k * delta * delta;
  }
  return start;
}

std::string starts_behind(const Target& target, const BodyParticles& body, const StartAgainstTarget& start) {
  return fmt::format(
      "body '{}' starts inside target '{}': {} of its {} particles are more than half a spacing "
      "behind the surface (the first at ({:.6g}, {:.6g}, {:.6g}) m, {:.3g} m deep), and the contact "
      "would throw them out; move the body clear of the target, or, for an open sheet whose faces "
      "point away from the body, set shape.flip: true",
      body.name, target.name, start.behind, body.positions.size(), start.first_behind.x(),
      start.first_behind.y(), start.first_behind.z(), start.first_behind_depth);
}

double kinetic_energy(const BodyParticles& body, const Material& material) {
  double mass = 0;
  for (const double v : body.volumes) mass += material.density * v;
  return 0.5 * mass * body.velocity.squaredNorm();
}

std::string overlap_report(int dim, const Target& target, const BodyParticles& body, const StartAgainstTarget& start,
                           bool allowed, double kinetic) {
  const std::string where =
      fmt::format("body '{}' starts with {} particles within their radius of target '{}' (deepest {:.3g} m)",
                  body.name, start.overlapping, target.name, start.deepest);
  if (allowed) return where + ": that depth is allowed (contact.initial_penetration: allow)";
  if (start.spring_energy <= 0.01 * kinetic) return where + ", penalised from t = 0";
  return fmt::format(
      "warning: {}: penalised from t = 0 (contact.initial_penetration: penalise), the contact would "
      "push them out with up to {:.3g} J{} (their springs' energy), {} the body's kinetic energy of {:.3g} J; use "
      "initial_penetration: allow, or move the body half a spacing clear of the target",
      where, start.spring_energy, dim == 2 ? " per m of depth" : "",
      kinetic > 0 ? fmt::format("{:.3g} times", start.spring_energy / kinetic) : std::string("against"),
      kinetic);
}

}  // namespace anvil::scene::detail
