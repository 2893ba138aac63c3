#pragma once
// The checkpoint file: a header, then named entries, each an array of fixed-size elements
// with its element size and count, then a trailer holding a hash of everything before it.
//
//   header   "ANVILCKP", u32 format version, u32 dimension, u64 particle count,
//            u64 hash of the resolved scene
//   entry    u32 name length, name, u32 element bytes, u64 element count, the elements
//   ...
//   trailer  "ANVILEND", u64 FNV-1a hash of every byte before the trailer
//
// Numbers are little-endian, as on every machine Anvil builds for; doubles are stored bit
// for bit, so a restored state is the saved one exactly. Whoever saves state (the solver,
// the run loop) names its entries and reads them back by name; the reader checks every
// entry's element size and the count a caller requires, and finish() that nothing was left
// unread, so a file from another version of Anvil is refused rather than half used. A file
// that is truncated, altered or not a checkpoint at all is refused when opened
// (CheckpointError naming the file, what is wrong and what to do), before anything is read.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace anvil::output {

// Bumped whenever what a checkpoint holds changes meaning (a renamed entry, a new kind of
// state); a checkpoint of another version is refused with a message that says so.
//   1: the first format.
//   2: the staggered leapfrog integrator: the solver's state lost v_half,
//      rho_half and S_half and gained rho_start and sigma_start. Version-1 checkpoints were
//      refused by the resolved scene's hash instead, with a message blaming a changed scene.
//   3: the deviatoric stress S and its rate dS hold their independent components (4 in 2-D,
//      6 in 3-D) instead of 3x3 matrices.
inline constexpr std::uint32_t checkpoint_format_version = 3;

struct CheckpointHeader {
  std::uint32_t format_version = checkpoint_format_version;
  std::uint32_t dimension = 0;
  std::uint64_t particles = 0;
  std::uint64_t scene_hash = 0;
};

// A checkpoint cannot be used: unreadable, truncated, corrupt, of another version, or not
// the state of the run being resumed. what() names the file and says what to do.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What can be stored as an element: numbers and fixed-size Eigen vectors and matrices of
// numbers, copied as their bytes.
template <class T>
concept CheckpointElement =
    std::is_arithmetic_v<T> ||
    (requires { typename T::Scalar; T::SizeAtCompileTime; } &&
     std::is_arithmetic_v<typename T::Scalar> && (T::SizeAtCompileTime > 0) &&
     sizeof(T) == static_cast<std::size_t>(T::SizeAtCompileTime) * sizeof(typename T::Scalar));

// 64-bit FNV-1a, for the trailer and the scene hash.
class Fnv1a {
 public:
  void add(const void* data, std::size_t bytes);
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};
std::uint64_t fnv1a(std::string_view text);

class CheckpointWriter {
 public:
  // Writes the header to `out`; entries follow, finish() writes the trailer. `file` names the
  // destination in messages.
  CheckpointWriter(std::ostream& out, const CheckpointHeader& header, std::filesystem::path file);

  template <CheckpointElement T>
  void value(std::string_view name, const T& v) {
    entry(name, sizeof(T), 1, &v);
  }
  template <CheckpointElement T>
  void array(std::string_view name, const std::vector<T>& v) {
    entry(name, sizeof(T), v.size(), v.data());
  }
  // An array whose reader knows its size (CheckpointReader::fixed_array).
  template <CheckpointElement T>
  void fixed_array(std::string_view name, const std::vector<T>& v) {
    array(name, v);
  }
  void text(std::string_view name, std::string_view s) { entry(name, 1, s.size(), s.data()); }
  // One member of every item, as an array: `items` keep their other members.
  template <class Item, CheckpointElement T>
  void members(std::string_view name, const std::vector<Item>& items, T Item::*member) {
    std::vector<T> column;
    column.reserve(items.size());
    for (const Item& item : items) column.push_back(item.*member);
    array(name, column);
  }
  // Throws OutputError naming the file if any write failed.
  void finish();
  const std::filesystem::path& file() const { return file_; }

 private:
  void entry(std::string_view name, std::size_t element_bytes, std::size_t count, const void* data);
  void put(const void* data, std::size_t bytes);

  std::ostream& out_;
  std::filesystem::path file_;
  Fnv1a hash_;
  std::set<std::string, std::less<>> names_;
};

class CheckpointReader {
 public:
  // Opens `file` and checks it whole: header, every entry's bounds and the trailer's hash.
  explicit CheckpointReader(std::filesystem::path file);

  const CheckpointHeader& header() const { return header_; }
  const std::filesystem::path& file() const { return file_; }
  bool has(std::string_view name) const { return entries_.find(name) != entries_.end(); }

  template <CheckpointElement T>
  void value(std::string_view name, T& v) {
    read(name, sizeof(T), 1, &v);
  }
  template <CheckpointElement T>
  void array(std::string_view name, std::vector<T>& v) {
    v.resize(count(name, sizeof(T)));
    read(name, sizeof(T), v.size(), v.data());
  }
  // An array of a size the caller has allocated already: the stored one must have as many
  // elements (a particle array of another scene does not).
  template <CheckpointElement T>
  void fixed_array(std::string_view name, std::vector<T>& v) {
    read(name, sizeof(T), v.size(), v.data());
  }
  std::string text(std::string_view name) {
    std::string s(count(name, 1), '\0');
    read(name, 1, s.size(), s.data());
    return s;
  }
  // The counterpart of CheckpointWriter::members: the stored column must have one value per
  // item of `items`.
  template <class Item, CheckpointElement T>
  void members(std::string_view name, std::vector<Item>& items, T Item::*member) {
    std::vector<T> column;
    array(name, column);
    if (column.size() != items.size()) mismatch(name, column.size(), items.size());
    for (std::size_t k = 0; k < items.size(); ++k) items[k].*member = column[k];
  }
  // Throws CheckpointError if an entry was never read: the file holds state this build of
  // Anvil does not know, so resuming from it would not continue the same run.
  void finish() const;

 private:
  struct Entry {
    std::uint64_t offset;  // of the first element
    std::uint32_t element_bytes;
    std::uint64_t count;
    bool read = false;
  };
  const Entry& find(std::string_view name, std::size_t element_bytes) const;
  std::size_t count(std::string_view name, std::size_t element_bytes) const;
  void read(std::string_view name, std::size_t element_bytes, std::size_t count, void* data);
  [[noreturn]] void mismatch(std::string_view name, std::size_t stored, std::size_t expected) const;
  [[noreturn]] void fail(const std::string& what) const;

  std::filesystem::path file_;
  std::ifstream in_;
  CheckpointHeader header_;
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace anvil::output
