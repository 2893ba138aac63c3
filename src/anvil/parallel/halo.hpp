#pragma once
// The particles of a distributed run: each rank owns some (Particles [0, owned)) and holds
// copies of the others' within reach of its own, the ghosts, appended after them. A pass
// loops over the owned particles and reads neighbours by index, ghosts included, so no pass
// knows whether the run is distributed. What keeps the sums partition-free is the neighbour
// list's order (by global id within each cell of a grid laid over the whole scene,
// neighbour_search.hpp): a particle's neighbours come in the same sequence on any rank, so
// its sums have the same bits for any number of ranks.
//
// The ghosts are chosen at each neighbour-list build: every particle within `reach` (the
// largest candidate radius) of the box around another rank's particles goes there with all
// its arrays. Between builds the same ghosts are kept and a stage's "fields read from
// neighbours" (StageInfo::neighbour_reads) are sent before it runs; fields that never
// change (mass, smoothing length, ...) only at the build.

#include "anvil/parallel/comm.hpp"
#include "anvil/particles.hpp"
#include "anvil/rk_correction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace anvil::parallel {

template <int Dim>
class Halo {
 public:
  using Vec = typename Particles<Dim>::Vec;

  Halo(const Comm& comm, Particles<Dim>& p, CorrectionCoefficients<Dim>& rk)
      : comm_(comm), p_(p), rk_(rk), send_(static_cast<std::size_t>(comm.size())),
        received_(static_cast<std::size_t>(comm.size()), 0) {}

  std::size_t ghosts() const { return p_.size() - p_.owned; }
  std::uint64_t bytes_sent() const { return bytes_sent_; }  // since the start, ghosts and migration
  std::uint64_t messages() const { return messages_; }
  double seconds() const { return seconds_; }  // wall time spent making, updating and moving ghosts

  // Drops the ghosts: every array back to the owned particles.
  void drop() {
    const std::size_t n = p_.owned;
    p_.for_each_array([n](const auto&, auto& a) {
      if (a.size() > n) a.resize(n);
    });
    resize_correction(n);
  }

  // Moves each owned particle to the rank `owner` names, with all its arrays, and puts the
  // owned particles in (body, global id) order so that each body's are one range again.
  void migrate(const std::vector<int>& owner) {
    const Timer timer(seconds_);
    const std::size_t n = p_.owned;
    if (owner.size() != n || p_.size() != n) throw std::logic_error("migrate: owned particles only, one owner each");
    std::vector<std::vector<std::uint32_t>> leaving(static_cast<std::size_t>(comm_.size()));
    std::vector<std::uint32_t> staying;
    for (std::size_t i = 0; i < n; ++i)
      (owner[i] == comm_.rank() ? staying : leaving[static_cast<std::size_t>(owner[i])]).push_back(static_cast<std::uint32_t>(i));
    const std::vector<char> flags = per_particle();
    std::vector<Bytes> out(leaving.size());
    for (std::size_t r = 0; r < leaving.size(); ++r) pack_all(out[r], leaving[r], flags);
    const std::vector<Bytes> in = comm_.exchange(out);
    std::size_t arriving = 0;
    for (const auto& b : in) arriving += Reader(b).template read<std::uint64_t>();
    // The staying ones in front (in their order: each moves down or stays), then the arrivals.
    for_each_per_particle(flags, [&](auto& a) {
      for (std::size_t k = 0; k < staying.size(); ++k) a[k] = a[staying[k]];
      a.resize(staying.size() + arriving);
    });
    std::size_t at = staying.size();
    for (const auto& b : in) at += unpack_all(b, at, flags);
    p_.owned = staying.size() + arriving;
    count_message(out);
    sort_owned();
  }

  // Sends every owned particle within `reach` of another rank's box there as a ghost, with
  // all its arrays. The boxes are those of the positions at the last list build (x_at_build:
  // the list is built from them), which are the present ones when a build follows. The
  // owned particles must have no ghosts yet (drop()).
  void make(double reach) {
    const Timer timer(seconds_);
    const std::size_t n = p_.owned;
    if (p_.size() != n || p_.x_at_build.size() != n) throw std::logic_error("halo: ghosts made twice, or before a build");
    const auto& x = p_.x_at_build;
    // Each rank's box around its owned particles.
    std::array<double, 2 * Dim> box;
    for (int d = 0; d < Dim; ++d) {
      box[d] = std::numeric_limits<double>::infinity();
      box[Dim + d] = -std::numeric_limits<double>::infinity();
    }
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < Dim; ++d) {
        box[d] = std::min(box[d], x[i][d]);
        box[Dim + d] = std::max(box[Dim + d], x[i][d]);
      }
    Bytes mine;
    append(mine, box.data(), box.size());
    const std::vector<Bytes> boxes = comm_.all_gather(mine);
    send_.assign(boxes.size(), {});
    for (std::size_t r = 0; r < boxes.size(); ++r) {
      if (static_cast<int>(r) == comm_.rank()) continue;
      std::array<double, 2 * Dim> b;
      Reader(boxes[r]).read(b.data(), b.size());
      if (!(b[0] <= b[Dim])) continue;  // a rank without particles
      for (std::size_t i = 0; i < n; ++i) {
        bool near = true;
        for (int d = 0; d < Dim && near; ++d) near = x[i][d] > b[d] - reach && x[i][d] < b[Dim + d] + reach;
        if (near) send_[r].push_back(static_cast<std::uint32_t>(i));
      }
    }
    const std::vector<char> flags = per_particle();
    std::vector<Bytes> out(send_.size());
    for (std::size_t r = 0; r < send_.size(); ++r) pack_all(out[r], send_[r], flags);
    const std::vector<Bytes> in = comm_.exchange(out);
    std::size_t ghosts = 0;
    received_.assign(in.size(), 0);
    for (std::size_t r = 0; r < in.size(); ++r) {
      received_[r] = Reader(in[r]).template read<std::uint64_t>();
      ghosts += received_[r];
    }
    for_each_per_particle(flags, [&](auto& a) { a.resize(n + ghosts); });
    std::size_t at = n;
    for (const auto& b : in) at += unpack_all(b, at, flags);
    count_message(out);
  }

  // Sends the ghosts' values of the named fields ("correction": the kernel correction's
  // coefficients) from their owners.
  void update(std::span<const std::string> names) {
    std::vector<std::string> moving;
    for (const auto& name : names)
      if (!fixed_between_builds(name) && std::find(moving.begin(), moving.end(), name) == moving.end())
        moving.push_back(name);
    if (moving.empty()) return;
    const Timer timer(seconds_);
    const std::size_t n = p_.owned;
    std::vector<Bytes> out(send_.size());
    for (std::size_t r = 0; r < send_.size(); ++r) {
      if (send_[r].empty()) continue;
      for (const auto& name : moving)
        visit(name, [&](auto& a) {
          for (const std::uint32_t i : send_[r]) append(out[r], a[i]);
        });
    }
    const std::vector<Bytes> in = comm_.exchange(out);
    if (std::find(moving.begin(), moving.end(), "correction") != moving.end()) resize_correction(p_.size());
    std::size_t at = n;
    for (std::size_t r = 0; r < in.size(); ++r) {
      if (received_[r] == 0) continue;
      Reader reader(in[r]);
      for (const auto& name : moving)
        visit(name, [&](auto& a) { reader.read(a.data() + at, received_[r]); });
      at += received_[r];
    }
    count_message(out);
  }

 private:
  struct Timer {
    double& total;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    explicit Timer(double& t) : total(t) {}
    ~Timer() { total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
  };

  // The fields no stage writes between two builds: sent with the ghosts only.
  static bool fixed_between_builds(const std::string& name) {
    for (const char* f : {"m", "h", "spacing", "body", "id", "x0", "x_at_build"})
      if (name == f) return true;
    return false;
  }

  template <class F>
  void visit(const std::string& name, F&& f) {
    if (name == "correction") {
      f(rk_.A), f(rk_.b), f(rk_.dA), f(rk_.db);
      return;
    }
    bool found = false;
    p_.for_each_array([&](const auto& array_name, auto& a) {
      if (array_name != name) return;
      found = true;
      if (a.size() != p_.size())
        throw std::logic_error(fmt::format("halo: the field '{}' has {} values for {} particles", name, a.size(), p_.size()));
      f(a);
    });
    if (!found) throw std::logic_error(fmt::format("halo: a stage reads the field '{}', which no module registered", name));
  }

  void resize_correction(std::size_t n) {
    if (rk_.A.empty()) return;  // no correction
    rk_.A.resize(n), rk_.b.resize(n), rk_.dA.resize(n), rk_.db.resize(n);
  }

  // The particles `which` with every per-particle array, after their count.
  void pack_all(Bytes& out, const std::vector<std::uint32_t>& which, const std::vector<char>& flags) {
    append(out, static_cast<std::uint64_t>(which.size()));
    if (which.empty()) return;
    for_each_per_particle(flags, [&](const auto& a) {
      for (const std::uint32_t i : which) append(out, a[i]);
    });
  }
  // Reads what pack_all wrote into the arrays from index `at` (sized for it); returns the
  // particles read.
  std::size_t unpack_all(const Bytes& in, std::size_t at, const std::vector<char>& flags) {
    Reader reader(in);
    const auto count = static_cast<std::size_t>(reader.template read<std::uint64_t>());
    if (count == 0) return 0;
    for_each_per_particle(flags, [&](auto& a) { reader.read(a.data() + at, count); });
    return count;
  }

  // The owned particles by (body, global id), every array permuted together, and the body
  // ranges from it.
  void sort_owned() {
    const std::size_t n = p_.owned;
    std::vector<std::uint32_t> from(n);
    std::iota(from.begin(), from.end(), 0u);
    std::sort(from.begin(), from.end(), [this](std::uint32_t a, std::uint32_t b) {
      return p_.body[a] != p_.body[b] ? p_.body[a] < p_.body[b] : p_.id[a] < p_.id[b];
    });
    p_.for_each_array([&](const auto&, auto& a) {
      if (a.size() != n) return;
      auto old = a;
      for (std::size_t i = 0; i < n; ++i) a[i] = old[from[i]];
    });
    p_.set_body_ranges();
  }

  void count_message(const std::vector<Bytes>& out) {
    for (const auto& b : out)
      if (!b.empty()) {
        bytes_sent_ += b.size();
        ++messages_;
      }
  }

  // Which arrays hold a value per owned particle (in for_each_array's order), agreed by all
  // ranks: a rank without particles cannot tell an empty per-particle array from one that is
  // not per particle.
  std::vector<char> per_particle() {
    std::vector<double> flags;
    const std::size_t n = p_.owned;
    p_.for_each_array([&](const auto&, const auto& a) { flags.push_back(n > 0 && a.size() == n ? 1.0 : 0.0); });
    comm_.max(flags);
    return {flags.begin(), flags.end()};
  }
  // Calls f(array) for each per-particle array.
  template <class F>
  void for_each_per_particle(const std::vector<char>& flags, F&& f) {
    std::size_t k = 0;
    p_.for_each_array([&](const auto&, auto& a) {
      if (flags[k++]) f(a);
    });
  }

  const Comm& comm_;
  Particles<Dim>& p_;
  CorrectionCoefficients<Dim>& rk_;
  std::vector<std::vector<std::uint32_t>> send_;  // per rank: the owned particles it holds as ghosts
  std::vector<std::size_t> received_;             // per rank: the ghosts it sent here
  std::uint64_t bytes_sent_ = 0, messages_ = 0;
  double seconds_ = 0;
};

}  // namespace anvil::parallel
