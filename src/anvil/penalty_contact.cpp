#include "anvil/exact_sum.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/passes.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace anvil {

// Eqs (9)-(14): the contact's Kuhn-Tucker conditions (gap >= 0, pressure >= 0, their
// product 0) in the weak form, regularised by a penalty on the penetration rate and one on
// the penetration depth, t = kappa_v gdot + kappa_g g while the particle penetrates; eqs
// (22)-(27) (method.md section 3) give the two constants and the gap. For each boundary
// particle (every particle when boundary detection is off) and each target, with x_c the
// closest surface point and n its outward normal:
//   delta = R - (x_i - x_c) . n,  R = dx/2                                   (26)
//   deltadot = -(v_i - v_surface) . n                                        (27)
//   sigma = rho_i c_i deltadot + E_i delta / h0 >= 0,  c_i = sqrt(E_i / rho_i) (24)
//   f_i = sigma A_i n,  A_i = dx (2-D, unit depth) or dx^2 (3-D)
// The two penalty stresses come from two bodies meeting at speed u: (22) sigma_v =
// rho1 c1 rho2 c2 / (rho1 c1 + rho2 c2) u and (23) sigma_g = E1 E2 / (E1 + E2) delta / h0;
// a rigid surface (E2, c2 -> infinity) leaves (24). Eq (21), the contact term with the
// corrected kernel: in this rigid-surface form the force on particle i has no sum over
// neighbours, so there is no kernel to correct here; the correction reaches the contact
// through the density and strain rates of (19)-(20).
// The reaction on the target is -f_i at x_c. Friction, when configured, is Coulomb's law
// regularised by a tangential penalty: the tangential traction grows by -k_t v_t dt with
// k_t = tangential_stiffness * E / h0 and is capped at mu sigma.
//
// Initial penetration (initial_penetration: allow). A particle placed on a target's surface
// starts with delta = R, which (24) meets with E R / h0 (E/3 at NPH 1.5): the layer is
// thrown off in a few steps. With allow, the depth a particle has at its first evaluation
// (t = 0; the deepest over the targets) is its allowance: only delta minus the allowance is
// penalised, by both terms of (24), and the allowance shrinks to the particle's deepest
// delta whenever that is smaller, so once out it is gone for good (LS-DYNA's "ignore
// initial penetrations" works so). One allowance per particle serves all targets. The
// penetration reported is the penalised depth.
//
// Broad phase. Only boundary particles are queried, a target only for particles inside its
// bounds inflated by the query radius, and the query stops early beyond that radius. A
// particle is not queried at all while its clearance at the last query, minus how far it and
// the targets have moved since, still exceeds its contact radius R: no target can be within
// R, so the query would find no contact (delta <= 0) and the result is the same bit for bit.

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The largest displacement of any point of the target between two times: that of a corner of
// its body bounds (the displacement is affine in the body point, its norm convex, so the
// largest is at a corner). Infinite for an unbounded surface that moves.
double largest_displacement(const geometry::RigidTarget& target, double t0, double t1) {
  const geometry::Pose a = target.pose(t0), b = target.pose(t1);
  if (a.rotation == b.rotation && a.translation == b.translation) return 0.0;
  const geometry::Aabb box = target.body_bounds();
  if (!box.min.allFinite() || !box.max.allFinite()) return inf;
  double largest = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 c((corner & 1) ? box.max.x() : box.min.x(), (corner & 2) ? box.max.y() : box.min.y(),
                 (corner & 4) ? box.max.z() : box.min.z());
    largest = std::max(largest, (b.to_world(c) - a.to_world(c)).norm());
  }
  return largest;
}

// Distance from x to the box (0 inside it); a lower bound of the distance to the surface in it.
double distance_to_box(const geometry::Aabb& box, const Vec3& x) {
  return (box.min - x).cwiseMax(x - box.max).cwiseMax(0.0).norm();
}

}  // namespace

template <int Dim>
ContactOutcome penalty_contact(Particles<Dim>& p, ContactFields<Dim> cf,
                               const std::vector<char>* is_boundary,
                               const std::vector<Target>& targets,
                               const std::vector<Material>& materials,
                               const PenaltyContact& params, double time, double dt,
                               ContactBroadPhase& broad) {
  const std::size_t nt = targets.size();
  std::vector<Vec3> origin(nt);
  std::vector<geometry::Aabb> bounds(nt);
  if (broad.travel.size() != nt) broad = {std::vector<double>(nt, 0.0), time, 0};
  double travel = 0.0;  // the sum over targets: a bound for each one's travel
  for (std::size_t t = 0; t < nt; ++t) {
    origin[t] = targets[t].surface->pose(time).translation;
    const geometry::Aabb body = targets[t].surface->body_bounds();
    if (body.min.allFinite() && body.max.allFinite())
      bounds[t] = targets[t].surface->bounds(time);
    else  // unbounded (a plane): every point is in its box
      bounds[t] = {Vec3::Constant(-inf), Vec3::Constant(inf)};
    broad.travel[t] += largest_displacement(*targets[t].surface, broad.last_time, time);
    travel += broad.travel[t];
  }
  broad.last_time = time;

  std::vector<double> E_of_body(p.bodies.size());
  for (std::size_t b = 0; b < p.bodies.size(); ++b)
    E_of_body[b] = youngs_modulus(materials[static_cast<std::size_t>(p.bodies[b].material)]);
  const bool detect = is_boundary != nullptr;
  const bool friction = cf.friction_traction != nullptr;
  const bool allowing = cf.allowance != nullptr;

  ContactOutcome out;
  out.reactions.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) out.reactions[t].name = targets[t].name;
  double max_pen = 0.0;
  ExactSum friction_power;
  // Per target the reaction force's and moment's components, exact (exact_sum.hpp): the same
  // bits whatever the threads' order and the ranks.
  std::vector<ExactSum> reaction(6 * nt);
  std::size_t queries = 0;

#pragma omp parallel reduction(max : max_pen) reduction(exact : friction_power) reduction(+ : queries) if (threaded(p.owned))
  {
    std::vector<ExactSum> mine(6 * nt);
    // The particles near a target cost a query each, the others a skip: the work is uneven.
    // Guided chunks, large first and down to 64 at the end, balance it without the threads
    // contending for many small ones (fixed chunks of 64 doubled the pass's share of a 2-D
    // step at 1e5 on two threads: docs/performance.md).
#pragma omp for schedule(guided, 64)
    for (std::size_t i = 0; i < p.owned; ++i) {
      cf.force[i].setZero();
      cf.penetration[i] = 0.0;
      if (detect && !(*is_boundary)[i]) {
        if (friction) (*cf.friction_traction)[i].setZero();
        // Inside the body at its first evaluation: nothing to allow.
        if (allowing && (*cf.allowance)[i] < 0.0) (*cf.allowance)[i] = 0.0;
        continue;
      }
      const double dx = p.spacing[i];
      const double R = 0.5 * dx;
      const double h0 = p.h[i];
      const double area = Dim == 2 ? dx : dx * dx;
      const double E = E_of_body[static_cast<std::size_t>(p.body[i])];
      const double rho = p.rho[i];
      const double c = std::sqrt(E / rho);
      Vec3 xi = Vec3::Zero(), vi = Vec3::Zero();
      xi.template head<Dim>() = p.x[i];
      vi.template head<Dim>() = p.v[i];
      bool touching = false;
      // The margin keeps the skip on the safe side of the round-off in the distances.
      const double moved = (p.x[i] - cf.x_at_query[i]).norm();
      if (cf.clearance[i] - moved - (travel - cf.travel_at_query[i]) > 1e-9 * R) {
        if (friction) (*cf.friction_traction)[i].setZero();
        if (allowing) (*cf.allowance)[i] = 0.0;  // no target within R: out
        continue;
      }
      // The first evaluation allows all of the particle's depth, so it penalises nothing.
      const double allowance = allowing ? (*cf.allowance)[i] : 0.0;
      const bool first = allowance < 0.0;
      double deepest = 0.0;
      // The query looks twice as far as the reach, so that a particle just out of reach
      // learns how far it is and can skip the next queries.
      const double radius = contact_reach(R, h0);
      double clearance = inf;
      for (std::size_t t = 0; t < nt; ++t) {
        const double to_box = distance_to_box(bounds[t], xi);
        if (to_box > radius) {
          clearance = std::min(clearance, to_box - radius);
          continue;
        }
        ++queries;
        const auto hit = targets[t].surface->closest(xi, time, 2.0 * radius);
        if (!hit) {
          clearance = std::min(clearance, radius);
          continue;
        }
        // No contact while the distance exceeds the radius; on the outside of a closed
        // surface (signed distance 1-Lipschitz) none either while it exceeds R.
        const double d = hit->signed_distance;
        const bool outside_closed = d >= 0.0 && targets[t].surface->closed();
        clearance = std::min(clearance, outside_closed ? d - R : std::abs(d) - radius);
        if (std::abs(d) > radius) continue;
        const Vec3& n = hit->normal;
        const double delta = R - (xi - hit->point).dot(n);  // (26)
        deepest = std::max(deepest, delta);
        const double depth = first ? 0.0 : delta - allowance;  // delta when nothing is allowed
        if (depth <= 0.0) continue;
        const Vec3 vrel = vi - hit->velocity;
        const double deltadot = -vrel.dot(n);  // (27)
        const double sigma = std::max(
            0.0, params.rate_factor * rho * c * deltadot + params.depth_factor * E * depth / h0);  // (24)
        Vec3 f = sigma * area * n;
        if (friction) {
          const Vec3 vt = vrel - vrel.dot(n) * n;
          Vec3 tt = Vec3::Zero();
          tt.template head<Dim>() = (*cf.friction_traction)[i];
          tt -= tt.dot(n) * n;  // the history follows the surface as it turns
          tt -= params.friction->tangential_stiffness * params.depth_factor * E / h0 * dt * vt;
          const double cap = params.friction->coefficient * sigma;
          if (tt.norm() > cap) tt *= cap / tt.norm();
          (*cf.friction_traction)[i] = tt.template head<Dim>();
          const Vec3 ft = area * tt;
          friction_power.add(ft.dot(vrel));
          f += ft;
          touching = true;
        }
        cf.force[i] += f.template head<Dim>();
        cf.penetration[i] = std::max(cf.penetration[i], depth);
        const Vec3 m = (hit->point - origin[t]).cross(f);
        for (int d = 0; d < 3; ++d) {
          mine[6 * t + static_cast<std::size_t>(d)].add(-f[d]);
          mine[6 * t + 3 + static_cast<std::size_t>(d)].add(-m[d]);
        }
      }
      if (allowing) (*cf.allowance)[i] = first ? deepest : std::min(allowance, deepest);
      cf.clearance[i] = clearance;
      cf.x_at_query[i] = p.x[i];
      cf.travel_at_query[i] = travel;
      if (friction && !touching) (*cf.friction_traction)[i].setZero();
      p.a[i] += cf.force[i] / p.m[i];  // the f^contact / m term of eq (2)
      max_pen = std::max(max_pen, cf.penetration[i]);
    }
#pragma omp critical
    for (std::size_t k = 0; k < reaction.size(); ++k) reaction[k] += mine[k];
  }
  // Of all ranks: every rank returns the same reports.
  const parallel::Comm& comm = parallel::world();
  for (auto& r : reaction) r.add_over_ranks(comm);
  friction_power.add_over_ranks(comm);
  for (std::size_t t = 0; t < nt; ++t)
    for (int d = 0; d < 3; ++d) {
      out.reactions[t].force[d] = reaction[6 * t + static_cast<std::size_t>(d)].value();
      out.reactions[t].moment[d] = reaction[6 * t + 3 + static_cast<std::size_t>(d)].value();
    }
  broad.queries = queries;
  out.max_penetration = comm.max(max_pen);
  out.friction_power = friction_power.value();
  return out;
}

template ContactOutcome penalty_contact<2>(Particles<2>&, ContactFields<2>, const std::vector<char>*,
                                           const std::vector<Target>&, const std::vector<Material>&,
                                           const PenaltyContact&, double, double, ContactBroadPhase&);
template ContactOutcome penalty_contact<3>(Particles<3>&, ContactFields<3>, const std::vector<char>*,
                                           const std::vector<Target>&, const std::vector<Material>&,
                                           const PenaltyContact&, double, double, ContactBroadPhase&);

}  // namespace anvil
