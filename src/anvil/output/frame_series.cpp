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

// The frame number of a file this writer names (particles_NNNNNN.vtu,
// target_STEM_NNNNNN.vtp), or -1 for any other file.
long frame_number(const std::string& name) {
  const bool ours = (name.rfind("particles_", 0) == 0 && name.ends_with(".vtu")) ||
                    (name.rfind("target_", 0) == 0 && name.ends_with(".vtp"));
  if (!ours || name.size() < 11) return -1;
  const std::string digits = name.substr(name.size() - 10, 6);
  if (name[name.size() - 11] != '_' || !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
    return -1;
  return std::stol(digits);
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

FrameSeries::FrameSeries(fs::path dir, std::vector<Target> targets, const std::vector<double>& earlier_frames)
    : dir_(std::move(dir)), pvd_path_(dir_ / "series.pvd") {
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
    entries_.push_back({time, 0, particle_file(frame_count_)});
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
  return fmt::format("{}/{}_{:06d}.vtu", frames_folder, parts_[0].file_stem, frame);
}

std::string FrameSeries::target_file(std::size_t target, std::size_t frame) const {
  return fmt::format("{}/{}_{:06d}.vtp", frames_folder, parts_.at(target + 1).file_stem, frame);
}

void FrameSeries::write_frame(double time, std::span<const FieldView> fields,
                              std::span<const SurfaceData> target_data) {
  const std::size_t target_count = parts_.size() - 1;
  if (!std::isfinite(time))
    throw NonFiniteError(fmt::format("refusing to write frame {} of '{}': time is {}",
                                     frame_count_, pvd_path_.string(), time));
  if (!entries_.empty() && !(time > entries_.back().time))
    throw std::invalid_argument(fmt::format(
        "frame {} at t = {} s is not later than the previous frame at t = {} s", frame_count_,
        time, entries_.back().time));
  if (!target_data.empty() && target_data.size() != target_count)
    throw std::invalid_argument(fmt::format("frame {}: surface data for {} targets, the run has {}",
                                            frame_count_, target_data.size(), target_count));

  const FieldView* position = nullptr;
  std::vector<FieldView> others;
  for (const FieldView& f : fields) {
    if (f.name == "position")
      position = &f;
    else
      others.push_back(f);
  }
  if (!position || position->components != 3)
    throw std::invalid_argument(
        fmt::format("frame {}: the fields need \"position\" with 3 components", frame_count_));

  // Frame files first, the .pvd last: until it is rewritten, the new frame is not listed.
  std::vector<Entry> added;
  added.push_back({time, 0, particle_file(frame_count_)});
  write_particles(dir_ / added.back().file, position->values, others);
  for (std::size_t t = 0; t < target_count; ++t) {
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
