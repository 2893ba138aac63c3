#include "anvil/output/frame_series.hpp"

#include "anvil/output/atomic_file.hpp"
#include "anvil/output/output_error.hpp"
#include "anvil/output/particle_frame.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

namespace anvil::output {
namespace fs = std::filesystem;

namespace {

constexpr const char* frames_folder = "frames";

// Scene names may hold anything; file names get letters, digits, '-' and '_' only.
std::string file_safe(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s;
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The frame number of a file this writer names (particles_NNNNNN.vtu, particles_NNNNNN.pvtu,
// its pieces particles_NNNNNN_rK.vtu, target_STEM_NNNNNN.vtp), or -1 for any other file.
long frame_number(const std::string& name) {
  const auto all_digits = [](const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
  };
  std::string stem;
  if (name.rfind("particles_", 0) == 0 && (name.ends_with(".vtu") || name.ends_with(".pvtu")))
    stem = name.substr(0, name.rfind('.'));
  else if (name.rfind("target_", 0) == 0 && name.ends_with(".vtp"))
    stem = name.substr(0, name.size() - 4);
  else
    return -1;
  if (const auto piece = stem.rfind("_r"); piece != std::string::npos && name.ends_with(".vtu") &&
                                           all_digits(stem.substr(piece + 2)))
    stem.resize(piece);
  if (stem.size() < 7 || stem[stem.size() - 7] != '_') return -1;
  const std::string digits = stem.substr(stem.size() - 6);
  return all_digits(digits) ? std::stol(digits) : -1;
}

// Removes the frames an earlier run left in the folder beyond the first `kept` (a resumed run
// keeps those up to its checkpoint, a new run none), so that the folder holds this run's
// frames only: a longer earlier run's last frames would otherwise pass for this one's.
void remove_later_frames(const fs::path& folder, std::size_t kept) {
  std::error_code ec;
  std::vector<fs::path> later;  // listed first, removed after: the listing sees no removal
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const long number = frame_number(it->path().filename().string());
    if (number >= 0 && static_cast<std::size_t>(number) >= kept) later.push_back(it->path());
  }
  if (ec)
    throw OutputError(fmt::format("cannot list the output folder '{}': {}", folder.string(), ec.message()));
  for (const fs::path& file : later) {
    fs::remove(file, ec);
    if (ec)
      throw OutputError(fmt::format("cannot remove the earlier run's frame {}: {}; remove it or choose another --out",
                                    file.string(), ec.message()));
  }
}

}  // namespace

FrameSeries::FrameSeries(fs::path dir, std::vector<Target> targets, const std::vector<double>& earlier_frames,
                         int pieces)
    : dir_(std::move(dir)), pvd_path_(dir_ / "series.pvd"), pieces_(pieces) {
  if (pieces < 0) throw std::invalid_argument(fmt::format("{}: {} pieces per frame", pvd_path_.string(), pieces));
  std::error_code ec;
  fs::create_directories(dir_ / frames_folder, ec);
  if (ec)
    throw OutputError(fmt::format("cannot create the output folder '{}': {}",
                                  (dir_ / frames_folder).string(), ec.message()));

  parts_.push_back({"particles", "particles", nullptr, {}});
  std::set<std::string> stems;
  for (const Target& t : targets) {
    if (!t.surface) throw std::invalid_argument(fmt::format("target '{}' has no surface", t.name));
    Part part{t.name, "target_" + file_safe(t.name), t.surface, t.surface->body_cells()};
    if (!stems.insert(part.file_stem).second)
      throw std::invalid_argument(fmt::format(
          "targets named '{}' and another give the same output file name '{}'; rename one",
          t.name, part.file_stem));
    parts_.push_back(std::move(part));
  }
  for (const double time : earlier_frames) {
    if (!entries_.empty() && !(time > entries_.back().time))
      throw std::invalid_argument(fmt::format("{}: earlier frame times must increase", pvd_path_.string()));
    entries_.push_back({time, 0, particle_file_as_written(frame_count_)});
    for (std::size_t t = 0; t + 1 < parts_.size(); ++t) entries_.push_back({time, t + 1, target_file(t, frame_count_)});
    ++frame_count_;
  }
  remove_later_frames(dir_ / frames_folder, frame_count_);
  write_pvd();
}

std::vector<double> FrameSeries::frame_times() const {
  std::vector<double> times;
  for (const Entry& e : entries_)
    if (e.part == 0) times.push_back(e.time);
  return times;
}

std::string FrameSeries::particle_file(std::size_t frame) const {
  return fmt::format("{}/{}_{:06d}.{}", frames_folder, parts_[0].file_stem, frame, pieces_ > 0 ? "pvtu" : "vtu");
}

std::string FrameSeries::piece_file(std::size_t frame, int rank) {
  return fmt::format("{}/particles_{:06d}_r{}.vtu", frames_folder, frame, rank);
}

std::string FrameSeries::particle_file_as_written(std::size_t frame) const {
  const std::string whole = fmt::format("{}/{}_{:06d}.pvtu", frames_folder, parts_[0].file_stem, frame);
  std::error_code ec;
  return fs::exists(dir_ / whole, ec) ? whole : fmt::format("{}/{}_{:06d}.vtu", frames_folder, parts_[0].file_stem, frame);
}

std::string FrameSeries::target_file(std::size_t target, std::size_t frame) const {
  return fmt::format("{}/{}_{:06d}.vtp", frames_folder, parts_.at(target + 1).file_stem, frame);
}

void FrameSeries::check_frame(double time, std::span<const SurfaceData> target_data) const {
  if (!std::isfinite(time))
    throw NonFiniteError(fmt::format("refusing to write frame {} of '{}': time is {}",
                                     frame_count_, pvd_path_.string(), time));
  if (!entries_.empty() && !(time > entries_.back().time))
    throw std::invalid_argument(fmt::format(
        "frame {} at t = {} s is not later than the previous frame at t = {} s", frame_count_,
        time, entries_.back().time));
  if (!target_data.empty() && target_data.size() != parts_.size() - 1)
    throw std::invalid_argument(fmt::format("frame {}: surface data for {} targets, the run has {}",
                                            frame_count_, target_data.size(), parts_.size() - 1));
}

namespace {

// Splits the fields into the points ("position", 3 components) and the rest.
std::pair<const FieldView*, std::vector<FieldView>> points_and_data(std::span<const FieldView> fields,
                                                                   std::size_t frame) {
  const FieldView* position = nullptr;
  std::vector<FieldView> others;
  for (const FieldView& f : fields) {
    if (f.name == "position")
      position = &f;
    else
      others.push_back(f);
  }
  if (!position || position->components != 3)
    throw std::invalid_argument(fmt::format("frame {}: the fields need \"position\" with 3 components", frame));
  return {position, others};
}

// The .pvtu of a frame: the arrays each piece has (as write_particles writes them: Float64,
// the first 3-component array the active vectors, the first 9-component one the tensors)
// and the pieces' files, relative to the .pvtu's folder.
std::string pvtu_text(const std::vector<FieldView>& data, std::size_t frame, int pieces) {
  static constexpr const char* tensor_components[9] = {"XX", "XY", "XZ", "YX", "YY", "YZ", "ZX", "ZY", "ZZ"};
  std::string active;
  for (const FieldView& f : data)
    if (f.components == 3) {
      active += fmt::format(" Vectors=\"{}\"", xml_escaped(f.name));
      break;
    }
  for (const FieldView& f : data)
    if (f.components == 9) {
      active += fmt::format(" Tensors=\"{}\"", xml_escaped(f.name));
      break;
    }
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <PUnstructuredGrid GhostLevel=\"0\">\n";
  xml += fmt::format("    <PPointData{}>\n", active);
  for (const FieldView& f : data) {
    xml += fmt::format("      <PDataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\"", xml_escaped(f.name),
                       f.components);
    if (f.components == 9)
      for (int c = 0; c < 9; ++c) xml += fmt::format(" ComponentName{}=\"{}\"", c, tensor_components[c]);
    xml += "/>\n";
  }
  xml +=
      "    </PPointData>\n"
      "    <PPoints>\n"
      "      <PDataArray type=\"Float64\" Name=\"position\" NumberOfComponents=\"3\"/>\n"
      "    </PPoints>\n";
  for (int r = 0; r < pieces; ++r)
    xml += fmt::format("    <Piece Source=\"{}\"/>\n", fs::path(FrameSeries::piece_file(frame, r)).filename().string());
  xml += "  </PUnstructuredGrid>\n</VTKFile>\n";
  return xml;
}

}  // namespace

void FrameSeries::write_frame(double time, std::span<const FieldView> fields,
                              std::span<const SurfaceData> target_data) {
  if (pieces_ > 0) throw std::logic_error("a series of pieces is written with write_frame_of_pieces");
  check_frame(time, target_data);
  const auto [position, others] = points_and_data(fields, frame_count_);
  // Frame files first, the .pvd last: until it is rewritten, the new frame is not listed.
  write_particles(dir_ / particle_file(frame_count_), position->values, others);
  add_frame(time, particle_file(frame_count_), target_data);
}

void FrameSeries::write_frame_of_pieces(double time, std::span<const FieldView> fields,
                                        std::span<const SurfaceData> target_data) {
  if (pieces_ == 0) throw std::logic_error("a series of whole frames is written with write_frame");
  check_frame(time, target_data);
  const auto [position, others] = points_and_data(fields, frame_count_);
  write_file_atomically(dir_ / particle_file(frame_count_), pvtu_text(others, frame_count_, pieces_));
  add_frame(time, particle_file(frame_count_), target_data);
}

void FrameSeries::write_piece(const fs::path& dir, std::size_t frame, int rank, std::span<const FieldView> fields) {
  const auto [position, others] = points_and_data(fields, frame);
  write_particles(dir / piece_file(frame, rank), position->values, others);
}

void FrameSeries::add_frame(double time, const std::string& particles, std::span<const SurfaceData> target_data) {
  std::vector<Entry> added;
  added.push_back({time, 0, particles});
  for (std::size_t t = 0; t + 1 < parts_.size(); ++t) {
    const Part& part = parts_[t + 1];
    added.push_back({time, t + 1, target_file(t, frame_count_)});
    write_surface(dir_ / added.back().file, part.body, part.surface->pose(time),
                  target_data.empty() ? SurfaceData{} : target_data[t]);
  }
  entries_.insert(entries_.end(), added.begin(), added.end());
  try {
    write_pvd();
  } catch (...) {
    entries_.resize(entries_.size() - added.size());  // the .pvd on disk does not list them
    throw;
  }
  ++frame_count_;
}

void FrameSeries::write_pvd() const {
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const Entry& e : entries_) {
    // {} prints the shortest text that reads back as the same double.
    xml += fmt::format("    <DataSet timestep=\"{}\" part=\"{}\" name=\"{}\" file=\"{}\"/>\n",
                       e.time, e.part, xml_escaped(parts_[e.part].name), e.file);
  }
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd_path_, xml);
}

}  // namespace anvil::output
