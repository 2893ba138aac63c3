#include "anvil/parallel/comm.hpp"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <utility>

#if ANVIL_WITH_MPI
#include <mpi.h>
#endif

namespace anvil::parallel {

namespace {
Comm& the_world() {
  static Comm comm;
  return comm;
}

#if ANVIL_WITH_MPI
MPI_Comm mpi(const Comm& c) { return static_cast<MPI_Comm>(c.native()); }

int checked_count(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("a message between ranks of more than 2 GiB");
  return static_cast<int>(bytes);
}

// Where each rank's part starts in the concatenation of parts of `counts` bytes, and the total.
std::pair<std::vector<int>, std::size_t> offsets(const std::vector<int>& counts) {
  std::vector<int> at(counts.size());
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    at[r] = checked_count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  return {at, total};
}

// The concatenation cut back into its parts.
std::vector<Bytes> split(const Bytes& all, const std::vector<int>& counts, const std::vector<int>& at) {
  std::vector<Bytes> out(counts.size());
  for (std::size_t r = 0; r < out.size(); ++r) out[r].assign(all.begin() + at[r], all.begin() + at[r] + counts[r]);
  return out;
}
#endif
}  // namespace

const Comm& world() { return the_world(); }

bool built_with_mpi() { return ANVIL_WITH_MPI != 0; }

bool launched_by_mpi() {
  // OpenMPI's mpirun, then PMI and PMIx launchers (srun, MPICH's hydra).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

Session::Session([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#if ANVIL_WITH_MPI
  if (!launched_by_mpi()) return;
  int provided = 0;
  // The OpenMP threads of a rank never call MPI: the main thread makes every call.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  started_ = true;
  Comm& c = the_world();
  c.native_ = static_cast<void*>(MPI_COMM_WORLD);
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
#endif
}

Session::~Session() {
#if ANVIL_WITH_MPI
  if (started_) MPI_Finalize();
#endif
}

void Comm::abort([[maybe_unused]] int code) const {
#if ANVIL_WITH_MPI
  if (native_) MPI_Abort(mpi(*this), code);
#endif
  std::exit(code);
}

std::vector<Bytes> Comm::all_gather(const Bytes& mine) const {
  if (!distributed()) return {mine};
#if ANVIL_WITH_MPI
  int n = checked_count(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_));
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, mpi(*this));
  const auto [at, total] = offsets(counts);
  Bytes all(total);
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, mpi(*this));
  return split(all, counts, at);
#else
  return {mine};
#endif
}

std::vector<Bytes> Comm::gather(const Bytes& mine) const {
  if (!distributed()) return {mine};
#if ANVIL_WITH_MPI
  int n = checked_count(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_));  // on rank 0; zeros elsewhere
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, mpi(*this));
  const auto [at, total] = offsets(counts);
  Bytes all(total);
  MPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, 0, mpi(*this));
  if (!root()) return {};
  return split(all, counts, at);
#else
  return {mine};
#endif
}

std::vector<Bytes> Comm::exchange(const std::vector<Bytes>& out) const {
  if (out.size() != static_cast<std::size_t>(size_)) throw std::logic_error("exchange: one message per rank");
  if (!distributed()) return out;
#if ANVIL_WITH_MPI
  const auto n = static_cast<std::size_t>(size_);
  std::vector<int> send(n), recv(n);
  for (std::size_t r = 0; r < n; ++r) send[r] = checked_count(out[r].size());
  MPI_Alltoall(send.data(), 1, MPI_INT, recv.data(), 1, MPI_INT, mpi(*this));
  const auto [send_at, total_out] = offsets(send);
  const auto [recv_at, total_in] = offsets(recv);
  Bytes flat;
  flat.reserve(total_out);
  for (const auto& b : out) flat.insert(flat.end(), b.begin(), b.end());
  Bytes in(total_in);
  MPI_Alltoallv(flat.data(), send.data(), send_at.data(), MPI_BYTE, in.data(), recv.data(), recv_at.data(),
                MPI_BYTE, mpi(*this));
  return split(in, recv, recv_at);
#else
  return out;
#endif
}

std::string Comm::broadcast(const std::string& from_root) const {
  if (!distributed()) return from_root;
#if ANVIL_WITH_MPI
  unsigned long long n = from_root.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, mpi(*this));
  std::string s = root() ? from_root : std::string(n, '\0');
  MPI_Bcast(s.data(), checked_count(s.size()), MPI_CHAR, 0, mpi(*this));
  return s;
#else
  return from_root;
#endif
}

Bytes Comm::broadcast(const Bytes& from_root) const {
  if (!distributed()) return from_root;
#if ANVIL_WITH_MPI
  unsigned long long n = from_root.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, mpi(*this));
  Bytes b = root() ? from_root : Bytes(n);
  // In pieces of at most 1 GiB: a count is an int.
  constexpr std::size_t piece = std::size_t{1} << 30;
  for (std::size_t at = 0; at < b.size(); at += piece)
    MPI_Bcast(b.data() + at, static_cast<int>(std::min(piece, b.size() - at)), MPI_BYTE, 0, mpi(*this));
  return b;
#else
  return from_root;
#endif
}

Bytes read_on_root(const Comm& comm, const std::function<Bytes()>& read) {
  if (!comm.distributed()) return read();
  Bytes bytes;
  std::exception_ptr failure;
  std::string message;
  if (comm.root()) {
    try {
      bytes = read();
    } catch (const std::exception& e) {
      failure = std::current_exception();
      message = e.what();
    }
  }
  // The outcome first: a rank that waited for bytes rank 0 never sends would hang.
  const std::string outcome = comm.broadcast(comm.root() ? (failure ? "failed:" + message : "read") : "");
  if (comm.root() && failure) std::rethrow_exception(failure);
  if (outcome != "read") throw std::runtime_error(outcome.substr(outcome.find(':') + 1));
  return comm.broadcast(bytes);
}

namespace {
// Every rank's values, combined in rank order with `op`: the same bits everywhere.
template <class T, class Op>
void combine(const Comm& c, std::span<T> v, Op op) {
  if (!c.distributed()) return;
  Bytes mine;
  append(mine, v.data(), v.size());
  const std::vector<Bytes> all = c.all_gather(mine);
  std::vector<T> other(v.size());
  for (std::size_t r = 0; r < all.size(); ++r) {
    Reader in(all[r]);
    in.read(other.data(), other.size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = r == 0 ? other[k] : op(v[k], other[k]);
  }
}
}  // namespace

void Comm::min(std::span<double> v) const {
  combine(*this, v, [](double a, double b) { return std::min(a, b); });
}
void Comm::max(std::span<double> v) const {
  combine(*this, v, [](double a, double b) { return std::max(a, b); });
}
void Comm::sum(std::span<double> v) const {
  combine(*this, v, [](double a, double b) { return a + b; });
}
double Comm::min(double v) const {
  min(std::span<double>(&v, 1));
  return v;
}
double Comm::max(double v) const {
  max(std::span<double>(&v, 1));
  return v;
}
double Comm::sum(double v) const {
  sum(std::span<double>(&v, 1));
  return v;
}
std::uint64_t Comm::sum(std::uint64_t v) const {
  combine(*this, std::span<std::uint64_t>(&v, 1), [](std::uint64_t a, std::uint64_t b) { return a + b; });
  return v;
}
bool Comm::any(bool v) const { return max(v ? 1.0 : 0.0) > 0.0; }

}  // namespace anvil::parallel
