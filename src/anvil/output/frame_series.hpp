#pragma once
// A run's results as a ParaView time series: DIR/series.pvd lists, for each output time, the
// particle frame DIR/frames/particles_NNNNNN.vtu and one DIR/frames/target_NAME_NNNNNN.vtp
// per rigid target, each target a separate part. A distributed run's particle frame is
// DIR/frames/particles_NNNNNN.pvtu instead, one data set for ParaView made of a piece per
// rank, particles_NNNNNN_rK.vtu, which each rank writes itself. The .pvd is rewritten
// atomically after every frame, so it is valid at any moment (ParaView may open a running
// job) and lists only frames whose files are complete.

#include "anvil/config.hpp"
#include "anvil/output/surface_frame.hpp"
#include "anvil/solver.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace anvil::output {

class FrameSeries {
 public:
  // Creates DIR and DIR/frames as needed and writes series.pvd (replacing one from an earlier
  // run) listing the frames at `earlier_frames`: none for a new run; for a resumed one, the
  // times of the frames it had written at its checkpoint, whose files are in DIR/frames
  // already. Each target's surface is taken once, in its body frame; frames pose it.
  // Throws OutputError if the folders cannot be made, std::invalid_argument if two target
  // names map to the same file name or the times do not increase.
  // `pieces`: 0 for one .vtu per frame, else the ranks whose pieces each frame's .pvtu
  // lists. A resumed run's earlier frames are listed as they are on disk (a .pvtu or a
  // .vtu: the run before the checkpoint may have had another number of ranks).
  FrameSeries(std::filesystem::path dir, std::vector<Target> targets,
              const std::vector<double>& earlier_frames = {}, int pieces = 0);

  // Writes frame number frame_count() at `time`: the particles from `fields`, which must
  // include "position" (3 components; it becomes the points, every other field point
  // data), each target posed at `time` with target_data[i] when given (empty span: no
  // surface data; otherwise one entry per target), then the updated .pvd. `time` must be
  // finite and later than the previous frame's. NaN or infinity anywhere: NonFiniteError,
  // and the frame is not listed.
  void write_frame(double time, std::span<const FieldView> fields,
                   std::span<const SurfaceData> target_data = {});
  // The same for a frame whose particles the ranks have written already, rank K to
  // piece_file(frame_count(), K) with write_particles: writes the .pvtu that lists the
  // pieces with the arrays of `fields` (their names and components; the values are not
  // read), the targets and the .pvd.
  void write_frame_of_pieces(double time, std::span<const FieldView> fields,
                             std::span<const SurfaceData> target_data = {});

  std::size_t frame_count() const { return frame_count_; }
  std::vector<double> frame_times() const;
  const std::filesystem::path& pvd_path() const { return pvd_path_; }
  // The frame files' names relative to DIR, e.g. "frames/particles_000012.vtu".
  std::string particle_file(std::size_t frame) const;
  static std::string piece_file(std::size_t frame, int rank);
  // Writes rank `rank`'s piece of frame `frame` into DIR/frames: `fields` as write_frame's.
  static void write_piece(const std::filesystem::path& dir, std::size_t frame, int rank,
                          std::span<const FieldView> fields);
  std::string target_file(std::size_t target, std::size_t frame) const;

 private:
  struct Part {
    std::string name;       // as shown in ParaView
    std::string file_stem;  // e.g. "target_die"
    std::shared_ptr<const geometry::RigidTarget> surface;  // null for the particles
    geometry::SurfaceCells body;
  };
  struct Entry {
    double time;
    std::size_t part;
    std::string file;
  };
  void write_pvd() const;
  void check_frame(double time, std::span<const SurfaceData> target_data) const;
  void add_frame(double time, const std::string& particles, std::span<const SurfaceData> target_data);
  std::string particle_file_as_written(std::size_t frame) const;  // an earlier frame's, from the disk

  std::filesystem::path dir_;
  std::filesystem::path pvd_path_;
  std::vector<Part> parts_;  // parts_[0] is the particles, then the targets in order
  std::vector<Entry> entries_;
  std::size_t frame_count_ = 0;
  int pieces_ = 0;
};

}  // namespace anvil::output
