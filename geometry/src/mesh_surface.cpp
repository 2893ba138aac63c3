// A read surface becomes a target, and travels between processes as bytes (mesh_import.hpp).
#include "anvil/geometry/mesh_import.hpp"

#include "mesh_targets.hpp"

#include <fmt/format.h>

#include <cstring>
#include <type_traits>

namespace anvil::geometry {

LoadedTarget make_target(MeshSurface surface) {
  LoadedTarget out;
  const bool closed = surface.report.closed;
  if (surface.report.dimension == 3)
    out.target = std::make_unique<detail::TriangleMeshTarget>(std::move(surface.vertices),
                                                              std::move(surface.triangles), closed);
  else
    out.target = std::make_unique<detail::PolylineTarget>(std::move(surface.vertices), std::move(surface.segments),
                                                          std::move(surface.segment_normals), closed);
  out.report = std::move(surface.report);
  return out;
}

namespace {

// The bytes are read by the same program that wrote them (another process of one run): plain
// copies of the values, in the order the fields are listed, no versioning.
class Writer {
 public:
  template <class T>
    requires std::is_arithmetic_v<T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof v);
  }
  void put(const Vec3& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    const auto* p = reinterpret_cast<const std::byte*>(s.data());
    bytes_.insert(bytes_.end(), p, p + s.size());
  }
  template <class T, std::size_t N>
  void put(const std::array<T, N>& a) {
    for (const T& v : a) put(v);
  }
  template <class T>
  void put(const std::vector<T>& values) {
    put(static_cast<std::uint64_t>(values.size()));
    for (const T& v : values) put(v);
  }
  std::vector<std::byte> take() { return std::move(bytes_); }

 private:
  std::vector<std::byte> bytes_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <class T>
    requires std::is_arithmetic_v<T>
  void get(T& v) {
    std::memcpy(&v, take(sizeof v), sizeof v);
  }
  void get(Vec3& v) {
    for (int k = 0; k < 3; ++k) get(v[k]);
  }
  void get(std::string& s) {
    const std::size_t n = count(1);
    const std::byte* p = take(n);
    s.assign(reinterpret_cast<const char*>(p), n);
  }
  template <class T, std::size_t N>
  void get(std::array<T, N>& a) {
    for (T& v : a) get(v);
  }
  template <class T>
  void get(std::vector<T>& values) {
    values.resize(count(1));
    for (T& v : values) get(v);
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  // A length, checked against what is left so that a damaged message cannot ask for more.
  std::size_t count(std::size_t least_bytes_each) {
    std::uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - at_) / least_bytes_each) cut_short();
    return static_cast<std::size_t>(n);
  }
  const std::byte* take(std::size_t n) {
    if (n > bytes_.size() - at_) cut_short();
    const std::byte* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  [[noreturn]] static void cut_short() {
    throw GeometryError("a mesh surface received from another process is cut short; the run's processes "
                        "must be the same program");
  }
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
};

// Every field of the report, in declaration order, for both directions.
template <class Report>
void report_fields(Report& r, auto&& each) {
  each(r.source), each(r.format), each(r.dimension);
  each(r.input_vertices), each(r.input_triangles), each(r.input_segments);
  each(r.merged_vertices), each(r.degenerate_faces), each(r.duplicate_faces), each(r.non_manifold_edges);
  each(r.split_vertices), each(r.reoriented_faces), each(r.boundary_edges);
  each(r.self_intersections_checked), each(r.self_intersections), each(r.flipped);
  each(r.vertices), each(r.triangles), each(r.segments), each(r.polylines), each(r.closed);
  each(r.bounds.min), each(r.bounds.max), each(r.warnings);
}

template <class Cad>
void cad_fields(Cad& c, auto&& each) {
  each(c.file_unit), each(c.solids), each(c.shells), each(c.faces), each(c.sewn), each(c.free_edges);
  each(c.deflection), each(c.angle_degrees), each(c.final_deflection), each(c.passes), each(c.max_distance);
}

}  // namespace

std::vector<std::byte> to_bytes(const MeshSurface& surface) {
  Writer w;
  const auto put = [&w](const auto& v) { w.put(v); };
  report_fields(surface.report, put);
  w.put(static_cast<std::uint8_t>(surface.report.cad.has_value()));
  if (surface.report.cad) cad_fields(*surface.report.cad, put);
  w.put(surface.vertices);
  w.put(surface.triangles);
  w.put(surface.segments);
  w.put(surface.segment_normals);
  return w.take();
}

MeshSurface surface_from_bytes(std::span<const std::byte> bytes) {
  Reader r(bytes);
  MeshSurface surface;
  const auto get = [&r](auto& v) { r.get(v); };
  report_fields(surface.report, get);
  std::uint8_t has_cad = 0;
  r.get(has_cad);
  if (has_cad) cad_fields(surface.report.cad.emplace(), get);
  r.get(surface.vertices);
  r.get(surface.triangles);
  r.get(surface.segments);
  r.get(surface.segment_normals);
  if (!r.done())
    throw GeometryError("a mesh surface received from another process has bytes past its end; the run's "
                        "processes must be the same program");
  return surface;
}

}  // namespace anvil::geometry
