#pragma once
// Struct-of-arrays particle storage. The core arrays are members, always allocated; an array
// that only an effect needs (plastic strain, temperature, contact force, ...) is owned by the
// field registry and exists only when that effect's module registered it, so an effect that
// is off costs no memory.
//
// Particles [0, owned) are the ones this process advances; every pass loops over them and
// reads neighbours by index, which may later include ghost copies appended after `owned`.
// Bodies are stored contiguously, so a per-body model (EOS, strength) is chosen once per
// body range, outside the particle loop.

#include "anvil/fields.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace anvil {

using Mat3 = Eigen::Matrix3d;

// The deviatoric stress as the particles store it. S is symmetric and, in plane strain,
// S_xz = S_yz = 0, so only its independent components are kept: (xx, yy, xy, zz) in 2-D and
// (xx, yy, zz, xy, yz, xz) in 3-D. stress_matrix() and stress_components() convert; a pass
// that reads S per neighbour indexes the components (stress_index).
template <int Dim>
using StressComponents = Eigen::Matrix<double, Dim == 2 ? 4 : 6, 1>;

// Where S(a, b), a and b < Dim, sits among the components.
template <int Dim>
constexpr int stress_index(int a, int b) {
  if (a == b) return a;
  if constexpr (Dim == 2) return 2;
  return a + b == 1 ? 3 : (a + b == 3 ? 4 : 5);  // xy, yz, xz
}

template <int Dim>
inline Mat3 stress_matrix(const StressComponents<Dim>& s) {
  Mat3 S;
  if constexpr (Dim == 2)
    S << s[0], s[2], 0.0, s[2], s[1], 0.0, 0.0, 0.0, s[3];
  else
    S << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];
  return S;
}

// The components of a symmetric S, from its upper triangle. (A rate formed as a 3x3 product,
// the Jaumann rate's S Omega^T + Omega S, may differ between its triangles in the last bit;
// the stress keeps one value for both.)
template <int Dim>
inline StressComponents<Dim> stress_components(const Mat3& S) {
  StressComponents<Dim> s;
  if constexpr (Dim == 2)
    s << S(0, 0), S(1, 1), S(0, 1), S(2, 2);
  else
    s << S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(1, 2), S(0, 2);
  return s;
}

// Whether a pass over n particles should fork threads: a pass over a few thousand particles
// takes microseconds, less than waking a team (far less on a loaded machine, where the
// waiting threads spin), so small scenes and unit tests run serially.
inline bool threaded(std::size_t n) { return n >= 4096; }

template <int Dim>
struct Particles {
  static_assert(Dim == 2 || Dim == 3, "particles live in 2-D or 3-D");
  using Vec = Eigen::Matrix<double, Dim, 1>;
  using Mat = Eigen::Matrix<double, Dim, Dim>;
  using Stress = StressComponents<Dim>;

  struct BodyRange {
    std::size_t begin, end;
    int material;
  };

  std::size_t owned = 0;
  std::vector<BodyRange> bodies;
  // The ranges from `body`, for owned particles stored body by body (after a distributed
  // run's migration or resume: a body's range may be empty).
  void set_body_ranges() {
    std::size_t i = 0;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      bodies[b].begin = i;
      while (i < owned && body[i] == static_cast<int>(b)) ++i;
      bodies[b].end = i;
    }
  }

  // ---- core state ----
  std::vector<Vec> x, v, x0;    // position, velocity, initial position
  std::vector<double> m;        // mass
  std::vector<double> rho, e;   // density, specific internal energy
  std::vector<Stress> S;        // deviatoric stress (StressComponents: plane strain carries S_zz)
  std::vector<double> h;        // smoothing length
  std::vector<double> spacing;  // initial particle spacing
  std::vector<int> body;        // body index
  // The particle's index in the scene's order. The solver reorders the particles (within each
  // body) for memory locality; output is written in this original order, so point ids in
  // frames stay the same for the whole run.
  std::vector<int> id;
  // Positions at the last neighbour-list build: the Verlet skin's reference, and what a
  // restart rebuilds the identical list from (neighbour_search.hpp).
  std::vector<Vec> x_at_build;
  // ---- derived each evaluation ----
  std::vector<double> p, c;     // pressure, bulk sound speed from the equation of state (time_step.cpp adds 4G/(3 rho))
  std::vector<Mat> L;           // velocity gradient dv^a/dx^b; strain_rate() and spin() are its parts
  // ---- rates ----
  std::vector<Vec> a;
  std::vector<double> drho, de;
  std::vector<Stress> dS;
  // The arrays the effects own, by name (fields.hpp): an effect's arrays live there only;
  // its module registers them and its passes are handed them.
  FieldRegistry<Dim> fields;

  // Sizes the core arrays for n particles, all zero.
  void allocate(std::size_t n) {
    for (auto* f : {&x, &v, &x0, &a}) f->assign(n, Vec::Zero());
    for (auto* f : {&m, &rho, &e, &h, &spacing, &p, &c, &drho, &de}) f->assign(n, 0.0);
    for (auto* f : {&S, &dS}) f->assign(n, Stress::Zero());
    L.assign(n, Mat::Zero());
    body.assign(n, 0);
    id.assign(n, 0);
    owned = n;
  }

  // Calls f(name, array) for every per-particle array: the core arrays above, then those
  // the effects registered. Whatever must treat all particle data the same way (the
  // reordering that permutes every array together, the checkpoint that writes and reads
  // them all, the memory figures) goes through here.
  template <class F>
  void for_each_array(F&& f) {
    f("x", x), f("v", v), f("x0", x0), f("m", m), f("rho", rho), f("e", e), f("S", S);
    f("h", h), f("spacing", spacing), f("body", body), f("id", id), f("x_at_build", x_at_build);
    f("p", p), f("c", c), f("L", L);
    f("a", a), f("drho", drho), f("de", de), f("dS", dS);
    fields.for_each(f);
  }
  template <class F>
  void for_each_array(F&& f) const {
    const_cast<Particles*>(this)->for_each_array([&](const auto& name, const auto& array) { f(name, array); });
  }

  std::size_t size() const { return x.size(); }
  // The strain rate (L + L^T)/2 and the spin (L - L^T)/2 of particle i, 3x3 so that 2-D
  // plane strain needs no special case; computed where they are used, not stored.
  Mat3 strain_rate(std::size_t i) const;
  Mat3 spin(std::size_t i) const;
  // The total stress in the body's plane, sigma = S - p I (S's Dim x Dim block; plane strain
  // keeps S_zz out of the forces).
  Mat total_stress(std::size_t i) const {
    return stress_matrix<Dim>(S[i]).template topLeftCorner<Dim, Dim>() - this->p[i] * Mat::Identity();
  }

  // What the passes fill anew every step (the volumes m / rho, the plain pair pass's stress
  // arrays, the viscosity's per-particle scalars), kept from one step to the next: a block
  // freed and allocated again is mapped afresh by glibc when it is larger than the largest
  // block freed before it (at most 32 MB), and its pages are then faulted in every step. Not
  // state: no checkpoint, reordering, halo or output reads it. The solver frees it before a
  // neighbour build, before output and before the state guard's check (release_scratch), so
  // that it adds nothing there.
  struct Scratch {
    std::vector<double> volume;
    std::vector<Mat> s, s_mean;
    std::vector<std::array<double, 4>> viscosity_scalars;
    std::vector<double> viscosity_share;
  };
  mutable Scratch scratch;
  void release_scratch() const { scratch = {}; }
  std::size_t scratch_bytes() const {
    return scratch.volume.capacity() * sizeof(double) + (scratch.s.capacity() + scratch.s_mean.capacity()) * sizeof(Mat) +
           scratch.viscosity_scalars.capacity() * sizeof(std::array<double, 4>) +
           scratch.viscosity_share.capacity() * sizeof(double);
  }

  // Bytes held by the per-particle arrays (their capacity), for the memory figures.
  std::size_t array_bytes() const {
    std::size_t total = 0;
    for_each_array([&](const auto&, const auto& a) {
      total += a.capacity() * sizeof(typename std::decay_t<decltype(a)>::value_type);
    });
    return total;
  }

  // A named output field. `fill` writes `components` doubles per owned particle.
  struct OutputField {
    std::string name;
    int components;
    std::function<void(std::vector<double>&)> fill;
  };
  std::vector<OutputField> outputs;

  void add_output(std::string name, int components, std::function<void(std::vector<double>&)> fill) {
    outputs.push_back({std::move(name), components, std::move(fill)});
  }
  // Scalars, Dim-vectors (written as 3 components, z = 0 in 2-D) and 3x3 tensors.
  void add_output(std::string name, const std::vector<double>& f) {
    add_output(std::move(name), 1, [this, &f](std::vector<double>& out) {
      out.assign(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(owned));
    });
  }
  void add_output(std::string name, const std::vector<Vec>& f) {
    add_output(std::move(name), 3, [this, &f](std::vector<double>& out) {
      out.assign(3 * owned, 0.0);
      for (std::size_t i = 0; i < owned; ++i)
        for (int d = 0; d < Dim; ++d) out[3 * i + d] = f[i][d];
    });
  }
  void add_output(std::string name, const std::vector<Mat3>& f) {
    add_output(std::move(name), 9, [this, &f](std::vector<double>& out) {
      out.resize(9 * owned);
      for (std::size_t i = 0; i < owned; ++i)
        for (int k = 0; k < 9; ++k) out[9 * i + k] = f[i](k / 3, k % 3);
    });
  }
};

// Embeds a Dim x Dim matrix in the top-left corner of a 3x3 one (plane strain: zero out of plane).
template <int Dim>
inline Mat3 embed(const Eigen::Matrix<double, Dim, Dim>& m) {
  Mat3 out = Mat3::Zero();
  out.template topLeftCorner<Dim, Dim>() = m;
  return out;
}

template <int Dim>
inline Mat3 Particles<Dim>::strain_rate(std::size_t i) const {
  const Mat3 L3 = embed<Dim>(L[i]);
  return 0.5 * (L3 + L3.transpose());
}
template <int Dim>
inline Mat3 Particles<Dim>::spin(std::size_t i) const {
  const Mat3 L3 = embed<Dim>(L[i]);
  return 0.5 * (L3 - L3.transpose());
}

// V_i = m_i / rho_i of every particle held (the ghosts too): what the pair loops read, once
// per particle rather than one division per pair. Written into the particles' scratch, valid
// until the next call.
template <int Dim>
const std::vector<double>& volumes(const Particles<Dim>& p) {
  std::vector<double>& volume = p.scratch.volume;
  volume.resize(p.size());
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.size(); ++i) volume[i] = p.m[i] / p.rho[i];
  return volume;
}

}  // namespace anvil
