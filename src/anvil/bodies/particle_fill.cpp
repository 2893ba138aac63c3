#include "anvil/bodies/particle_fill.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string_view>

namespace anvil {

namespace {

constexpr double pi = 3.14159265358979323846;

// A mistyped unit (mm for m) would otherwise try to allocate terabytes.
constexpr double max_particles = 1e9;

[[noreturn]] void fail(std::string_view function, const std::string& message) {
  throw std::invalid_argument(fmt::format("{}: {}", function, message));
}

void check_dimension(std::string_view function, int dimension) {
  if (dimension != 2 && dimension != 3) {
    fail(function, fmt::format("dimension must be 2 or 3, got {}", dimension));
  }
}

void check_positive(std::string_view function, std::string_view what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    fail(function, fmt::format("{} must be a positive length in metres, got {}", what, value));
  }
}

void check_finite(std::string_view function, std::string_view what, const Vec3& point) {
  if (!point.allFinite()) {
    fail(function,
         fmt::format("{} ({}, {}, {}) is not finite", what, point.x(), point.y(), point.z()));
  }
}

void check_count(std::string_view function, double count) {
  if (count > max_particles) {
    fail(function, fmt::format("would place about {:.3g} particles (limit {:.0e}); is the "
                               "spacing in metres?",
                               count, max_particles));
  }
}

// Number of cells of size spacing along an extent, at least one.
long cells_along(std::string_view function, std::string_view what, double extent, double spacing) {
  const long cells = std::lround(extent / spacing);
  if (cells < 1) {
    fail(function, fmt::format("the {} ({} m) is less than half the particle spacing ({} m)", what,
                               extent, spacing));
  }
  return cells;
}

// The cell-centred lattice of cells[a] points along axis a, symmetric about centre, with
// the step extent[a] / cells[a] along each axis: the cells tile the extent exactly, so the
// outer particles sit half a step inside the faces and the volumes sum to the extent's. With
// the step fixed at the spacing instead, an extent that is not a whole number of spacings
// would leave the outer layers up to half a spacing inside or outside the faces: a bar
// standing on an anvil would start already pressed into it. keep() sees the offset from the
// centre, which is exact (a half-integer times the step), so a symmetric shape selects a
// symmetric set of points whatever round-off the centre brings.
template <typename Keep>
ParticleCloud lattice(std::string_view function, int dimension, const Vec3& centre,
                      const std::array<long, 3>& cells, const Vec3& extent, const Keep& keep) {
  check_count(function, static_cast<double>(cells[0]) * static_cast<double>(cells[1]) *
                            static_cast<double>(cells[2]));
  Vec3 step = Vec3::Ones();
  for (int a = 0; a < dimension; ++a) step[a] = extent[a] / static_cast<double>(cells[a]);
  const auto offset = [&step](int a, long i, long n) {
    return (static_cast<double>(i) - 0.5 * static_cast<double>(n - 1)) * step[a];
  };
  const double volume = dimension == 2 ? step.x() * step.y() : step.x() * step.y() * step.z();
  ParticleCloud cloud;
  for (long k = 0; k < cells[2]; ++k) {
    for (long j = 0; j < cells[1]; ++j) {
      for (long i = 0; i < cells[0]; ++i) {
        const Vec3 d(offset(0, i, cells[0]), offset(1, j, cells[1]),
                     dimension == 2 ? 0.0 : offset(2, k, cells[2]));
        if (!keep(d)) continue;
        cloud.positions.push_back(centre + d);
        cloud.volumes.push_back(volume);
      }
    }
  }
  if (cloud.positions.empty()) {
    fail(function, fmt::format("no lattice point of step ({}, {}, {}) m falls inside the shape; "
                               "the spacing is too coarse for it",
                               step.x(), step.y(), step.z()));
  }
  return cloud;
}

// The plane of a 2-D simulation is z = 0 whatever z the scene gives.
Vec3 in_plane(int dimension, const Vec3& point) {
  return dimension == 2 ? Vec3(point.x(), point.y(), 0.0) : point;
}

struct BoxLattice {
  Vec3 centre;
  std::array<long, 3> cells;
  Vec3 extent;
};

BoxLattice box_lattice(std::string_view function, int dimension, const Vec3& min, const Vec3& max,
                       double spacing) {
  check_dimension(function, dimension);
  check_positive(function, "spacing", spacing);
  check_finite(function, "min", min);
  check_finite(function, "max", max);
  BoxLattice box{in_plane(dimension, 0.5 * (min + max)), {1, 1, 1}, max - min};
  constexpr std::array<std::string_view, 3> extent_names = {"width along x", "width along y",
                                                            "width along z"};
  for (int a = 0; a < dimension; ++a) {
    if (!(max[a] > min[a])) {
      fail(function, fmt::format("the box is empty: max {} = {} is not above min {} = {}", "xyz"[a],
                                 max[a], "xyz"[a], min[a]));
    }
    box.cells[a] = cells_along(function, extent_names[a], max[a] - min[a], spacing);
  }
  return box;
}

void check_length(std::string_view function, int dimension, double length) {
  if (dimension == 2 && length != 0.0) {
    fail(function, fmt::format("a 2-D disc has no length, got {} (give 0)", length));
  }
  if (dimension == 3) check_positive(function, "length", length);
}

}  // namespace

ParticleCloud fill_box(int dimension, const Vec3& min, const Vec3& max, double spacing) {
  const BoxLattice box = box_lattice("fill_box", dimension, min, max, spacing);
  return lattice("fill_box", dimension, box.centre, box.cells, box.extent,
                 [](const Vec3&) { return true; });
}

ParticleCloud fill_inside(int dimension, const Vec3& min, const Vec3& max, double spacing,
                          const std::function<bool(const Vec3&)>& inside) {
  const BoxLattice box = box_lattice("fill_inside", dimension, min, max, spacing);
  return lattice("fill_inside", dimension, box.centre, box.cells, box.extent,
                 [&](const Vec3& d) { return inside(box.centre + d); });
}

ParticleCloud fill_disc(int dimension, const Vec3& center, double radius, double spacing,
                        double length) {
  constexpr std::string_view function = "fill_disc";
  check_dimension(function, dimension);
  check_positive(function, "spacing", spacing);
  check_positive(function, "radius", radius);
  check_finite(function, "center", center);
  check_length(function, dimension, length);
  const long across = cells_along(function, "diameter", 2.0 * radius, spacing);
  const long layers = dimension == 3 ? cells_along(function, "length", length, spacing) : 1;
  const double r2 = radius * radius;
  return lattice(function, dimension, in_plane(dimension, center), {across, across, layers},
                 Vec3(2.0 * radius, 2.0 * radius, length), [r2](const Vec3& d) { return d.x() * d.x() + d.y() * d.y() <= r2; });
}

ParticleCloud fill_sphere(const Vec3& center, double radius, double spacing) {
  constexpr std::string_view function = "fill_sphere";
  check_positive(function, "spacing", spacing);
  check_positive(function, "radius", radius);
  check_finite(function, "center", center);
  const long across = cells_along(function, "diameter", 2.0 * radius, spacing);
  const double r2 = radius * radius;
  return lattice(function, 3, center, {across, across, across}, Vec3::Constant(2.0 * radius),
                 [r2](const Vec3& d) { return d.squaredNorm() <= r2; });
}

ParticleCloud fill_rings(int dimension, const Vec3& center, double radius, double spacing,
                         double length) {
  constexpr std::string_view function = "fill_rings";
  check_dimension(function, dimension);
  check_positive(function, "spacing", spacing);
  check_positive(function, "radius", radius);
  check_finite(function, "center", center);
  check_length(function, dimension, length);
  const long rings = cells_along(function, "radius", radius, spacing);
  const double dr = radius / static_cast<double>(rings);
  const long layers = dimension == 3 ? cells_along(function, "length", length, spacing) : 1;
  const double thickness = dimension == 3 ? length / static_cast<double>(layers) : 1.0;
  check_count(function, pi * static_cast<double>(rings * rings * layers));

  // One layer about the centre, in its own plane, then copied to each layer.
  std::vector<Eigen::Vector2d> disc;
  std::vector<double> areas;
  for (long k = 1; k <= rings; ++k) {
    const double r = (static_cast<double>(k) - 0.5) * dr;
    // The annulus [(k - 1) dr, k dr] has area 2 pi r dr = pi (2k - 1) dr^2.
    const long count = std::lround(pi * static_cast<double>(2 * k - 1));
    const double area = 2.0 * pi * r * dr / static_cast<double>(count);
    const double stagger = k % 2 == 0 ? 0.5 : 0.0;
    for (long j = 0; j < count; ++j) {
      const double angle =
          2.0 * pi * (static_cast<double>(j) + stagger) / static_cast<double>(count);
      disc.emplace_back(r * std::cos(angle), r * std::sin(angle));
      areas.push_back(area);
    }
  }

  const Vec3 origin = in_plane(dimension, center);
  ParticleCloud cloud;
  cloud.positions.reserve(disc.size() * static_cast<std::size_t>(layers));
  cloud.volumes.reserve(disc.size() * static_cast<std::size_t>(layers));
  for (long m = 0; m < layers; ++m) {
    const double z =
        dimension == 3 ? (static_cast<double>(m) + 0.5) * thickness - 0.5 * length : 0.0;
    for (std::size_t p = 0; p < disc.size(); ++p) {
      cloud.positions.push_back(origin + Vec3(disc[p].x(), disc[p].y(), z));
      cloud.volumes.push_back(areas[p] * thickness);
    }
  }
  return cloud;
}

}  // namespace anvil
