#pragma once
// Initial particle positions and volumes for the scene's bodies. In 2-D every position has
// z = 0 and a volume is an area times unit depth (m^2 * 1 m).
//
// Lattice fills (box, disc, cylinder, sphere, inside) use a rectangular lattice, cell-
// centred and symmetric about the shape's centre, whose cells tile the shape's extent
// exactly: along an axis of extent L (a box side, a diameter, a cylinder's length) there
// are N = round(L/dx) cells of size L/N, within dx/(2N) of the spacing dx. So the outer
// cell faces lie on the box's faces (a bar standing on an anvil touches it, not reaches
// into it) and each particle owns its cell, of volume the product of the cell sizes.
//
// Invalid arguments (dimension not 2 or 3, spacing or radius not > 0, an empty box, a shape
// thinner than half the spacing, a shape that no lattice point falls in) throw
// std::invalid_argument naming the function and the value.

#include <functional>
#include <vector>

#include "anvil/config.hpp"

namespace anvil {

struct ParticleCloud {
  std::vector<Vec3> positions;
  std::vector<double> volumes;
};

// The box [min, max] (in 2-D only x and y are used).
ParticleCloud fill_box(int dimension, const Vec3& min, const Vec3& max, double spacing);

// 2-D: the disc of the given radius about center (length must be 0).
// 3-D: the cylinder of that radius along z, centred on center, spanning center.z +- length/2.
ParticleCloud fill_disc(int dimension, const Vec3& center, double radius, double spacing,
                        double length = 0);

ParticleCloud fill_sphere(const Vec3& center, double radius, double spacing);

// Particles on concentric circles, the paper's rod (section 3.2): N = round(radius/spacing)
// rings at radii (k - 1/2) dr, k = 1..N, dr = radius/N (equal to the spacing when the radius
// is a multiple of it, within spacing/(2N) otherwise), so that ring k owns the annulus
// [(k - 1) dr, k dr] and the outer ring ends exactly at the radius. Ring k holds
// round(pi (2k - 1)) particles, about dr apart (3 on the innermost), alternate rings turned
// by half a step so that no radial lines form; each particle's volume is its share of its
// annulus, so the volumes sum to pi radius^2 exactly. In 3-D the disc is extruded along z into
// round(length/spacing) equal layers spanning center.z +- length/2, summing to
// pi radius^2 length.
ParticleCloud fill_rings(int dimension, const Vec3& center, double radius, double spacing,
                         double length = 0);

// The lattice points of the box [min, max] for which inside(point) is true, e.g. a closed-mesh
// containment test.
ParticleCloud fill_inside(int dimension, const Vec3& min, const Vec3& max, double spacing,
                          const std::function<bool(const Vec3&)>& inside);

}  // namespace anvil
