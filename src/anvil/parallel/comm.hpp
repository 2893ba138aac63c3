#pragma once
// The processes of a run and the messages between them. A run that mpirun or srun starts,
// in a build with MPI (ANVIL_MPI), has one process per rank; any other run is one process,
// and every call below is then the identity (or a copy). The distributed step (halo.hpp)
// and the run's output (rank 0 writes the files) are written against these calls only, so
// a build without MPI compiles and runs the same code.
//
// Every call here is collective: all ranks make it, in the same order.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace anvil::parallel {

using Bytes = std::vector<std::byte>;

class Comm {
 public:
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  double min(double v) const;
  double max(double v) const;
  double sum(double v) const;  // in rank order: the same bits on every rank
  std::uint64_t sum(std::uint64_t v) const;
  // Element by element, in place.
  void min(std::span<double> v) const;
  void max(std::span<double> v) const;
  void sum(std::span<double> v) const;
  bool any(bool v) const;

  // Sends out[r] to rank r (out has size() entries) and returns what each rank sent here.
  std::vector<Bytes> exchange(const std::vector<Bytes>& out) const;
  // Every rank's bytes on rank 0, in rank order (empty elsewhere).
  std::vector<Bytes> gather(const Bytes& mine) const;
  // Every rank's bytes on every rank, in rank order.
  std::vector<Bytes> all_gather(const Bytes& mine) const;
  // Rank 0's string (bytes) on every rank.
  std::string broadcast(const std::string& from_root) const;
  Bytes broadcast(const Bytes& from_root) const;
  // Stops every process of the run with this exit code (MPI_Abort); returns only without MPI.
  [[noreturn]] void abort(int code) const;

  // The MPI communicator (an MPI_Comm), for the partitioner; null without MPI.
  void* native() const { return native_; }

 private:
  friend class Session;
  int rank_ = 0, size_ = 1;
  void* native_ = nullptr;
};

// The run's processes: one process unless a Session started MPI.
const Comm& world();

// What one rank reads and every rank uses (a mesh file): rank 0 calls `read`, and its bytes
// reach every rank. When `read` throws, rank 0 rethrows its exception and every other rank
// throws a std::runtime_error with the same message, so that all report one failure.
Bytes read_on_root(const Comm& comm, const std::function<Bytes()>& read);

// Starts MPI for the lifetime of the object when the process was started by mpirun or srun
// (their environment says so), in a build with MPI; otherwise does nothing, so that a plain
// run never waits for an MPI start-up.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

 private:
  [[maybe_unused]] bool started_ = false;  // MPI_Init ran (builds with MPI only)
};

// Whether the build has MPI, and whether this process was started as one of several ranks.
bool built_with_mpi();
bool launched_by_mpi();

// Byte packing for the messages: trivially copyable values appended to and read from Bytes.
template <class T>
void append(Bytes& out, const T* values, std::size_t count) {
  if (count == 0) return;
  const std::size_t at = out.size();
  out.resize(at + count * sizeof(T));
  std::memcpy(out.data() + at, static_cast<const void*>(values), count * sizeof(T));
}
template <class T>
void append(Bytes& out, const T& value) {
  append(out, &value, 1);
}
class Reader {
 public:
  explicit Reader(const Bytes& in) : in_(in) {}
  template <class T>
  void read(T* values, std::size_t count) {
    const std::size_t n = count * sizeof(T);
    if (at_ + n > in_.size()) throw std::out_of_range("message shorter than its contents");
    std::memcpy(static_cast<void*>(values), in_.data() + at_, n);
    at_ += n;
  }
  template <class T>
  T read() {
    T v;
    read(&v, 1);
    return v;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  const Bytes& in_;
  std::size_t at_ = 0;
};

}  // namespace anvil::parallel
