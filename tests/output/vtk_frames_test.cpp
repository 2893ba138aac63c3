// Frames, surfaces and the series are read back with VTK's own readers: what ParaView sees.

#include "anvil/output/frame_series.hpp"
#include "anvil/output/output_error.hpp"
#include "anvil/output/particle_frame.hpp"
#include "anvil/output/surface_frame.hpp"
#include "box_target.hpp"
#include "scratch_dir.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPUnstructuredGridReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <Eigen/Geometry>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <vector>

namespace anvil::output {
namespace {

using test::file_names;
using test::read_text;
using test::scratch_dir;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct Particles {
  std::vector<double> position, velocity, von_mises, stress;
  std::vector<FieldView> fields() const {
    return {{"velocity", 3, velocity}, {"von_mises", 1, von_mises}, {"stress", 9, stress}};
  }
};

Particles four_particles() {
  Particles p;
  for (int i = 0; i < 4; ++i) {
    p.position.insert(p.position.end(), {0.1 * i, 0.2 * i, -0.3 * i});
    p.velocity.insert(p.velocity.end(), {1.0 + i, 2.0 + i, 3.0 + i});
    p.von_mises.push_back(1e8 * (i + 1));
    for (int c = 0; c < 9; ++c) p.stress.push_back(100.0 * i + c);
  }
  return p;
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::filesystem::path& path) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

vtkSmartPointer<vtkPolyData> read_vtp(const std::filesystem::path& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

void expect_array(vtkDataArray* array, int components, const std::vector<double>& values) {
  ASSERT_NE(array, nullptr);
  ASSERT_EQ(array->GetNumberOfComponents(), components);
  ASSERT_EQ(array->GetNumberOfTuples() * components, static_cast<vtkIdType>(values.size()));
  for (std::size_t k = 0; k < values.size(); ++k)
    EXPECT_EQ(array->GetComponent(static_cast<vtkIdType>(k) / components, int(k) % components),
              values[k]) << array->GetName() << " value " << k;
}

TEST(ParticleFrame, ReadsBackAsVertexCellsWithEveryField) {
  const auto dir = scratch_dir();
  const Particles p = four_particles();
  write_particles(dir / "p.vtu", p.position, p.fields());

  auto grid = read_vtu(dir / "p.vtu");
  ASSERT_EQ(grid->GetNumberOfPoints(), 4);
  ASSERT_EQ(grid->GetNumberOfCells(), 4);
  for (vtkIdType c = 0; c < 4; ++c) {
    EXPECT_EQ(grid->GetCellType(c), VTK_VERTEX);
    EXPECT_EQ(grid->GetCell(c)->GetPointId(0), c);
  }
  expect_array(grid->GetPoints()->GetData(), 3, p.position);
  vtkPointData* data = grid->GetPointData();
  EXPECT_EQ(data->GetNumberOfArrays(), 3);
  expect_array(data->GetArray("velocity"), 3, p.velocity);
  expect_array(data->GetArray("von_mises"), 1, p.von_mises);
  expect_array(data->GetArray("stress"), 9, p.stress);
  EXPECT_STREQ(data->GetArray("stress")->GetComponentName(1), "XY");
  ASSERT_NE(data->GetTensors(), nullptr);
  EXPECT_STREQ(data->GetTensors()->GetName(), "stress");
  ASSERT_NE(data->GetVectors(), nullptr);
  EXPECT_STREQ(data->GetVectors()->GetName(), "velocity");

  const std::string text = read_text(dir / "p.vtu");
  EXPECT_THAT(text, HasSubstr("compressor=\"vtkZLibDataCompressor\""));
  EXPECT_THAT(text, HasSubstr("format=\"appended\""));
}

TEST(ParticleFrame, RefusesNaNNamingFieldAndParticleAndWritesNothing) {
  const auto dir = scratch_dir();
  Particles p = four_particles();
  p.velocity[3 * 2 + 1] = std::numeric_limits<double>::quiet_NaN();
  try {
    write_particles(dir / "p.vtu", p.position, p.fields());
    FAIL() << "expected NonFiniteError";
  } catch (const NonFiniteError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'velocity'"));
    EXPECT_THAT(e.what(), HasSubstr("particle 2, component 1"));
  }
  EXPECT_TRUE(file_names(dir).empty());
}

TEST(ParticleFrame, RefusesInfinitePositions) {
  const auto dir = scratch_dir();
  Particles p = four_particles();
  p.position[3 * 3] = std::numeric_limits<double>::infinity();
  try {
    write_particles(dir / "p.vtu", p.position, p.fields());
    FAIL() << "expected NonFiniteError";
  } catch (const NonFiniteError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'position' is inf at particle 3, component 0"));
  }
  EXPECT_TRUE(file_names(dir).empty());
}

TEST(ParticleFrame, RefusesFieldsOfTheWrongSizeOrWidth) {
  const auto dir = scratch_dir();
  const Particles p = four_particles();
  const std::vector<double> three(3, 1.0);
  const std::vector<FieldView> short_field{{"density", 1, three}};
  EXPECT_THROW(write_particles(dir / "p.vtu", p.position, short_field), std::invalid_argument);
  const std::vector<FieldView> two_wide{{"v2", 2, p.stress}};
  EXPECT_THROW(write_particles(dir / "p.vtu", p.position, two_wide), std::invalid_argument);
  const std::vector<FieldView> twice{{"a", 1, p.von_mises}, {"a", 1, p.von_mises}};
  EXPECT_THROW(write_particles(dir / "p.vtu", p.position, twice), std::invalid_argument);
  EXPECT_TRUE(file_names(dir).empty());
}

TEST(SurfaceFrame, TrianglesAreMovedByThePoseAndKeepTheirCellData) {
  const auto dir = scratch_dir();
  const test::BoxTarget box({0, 0, 0}, {1, 2, 3});
  const geometry::SurfaceCells body = box.body_cells();
  geometry::Pose pose;
  pose.rotation = Eigen::AngleAxisd(M_PI / 2, geometry::Vec3::UnitZ()).toRotationMatrix();
  pose.translation = {10, 0, 0};
  std::vector<double> pressure(body.cells.size());
  for (std::size_t c = 0; c < pressure.size(); ++c) pressure[c] = 1e6 * double(c);
  write_surface(dir / "box.vtp", body, pose, {{{"contact_pressure", 1, pressure}}, {}});

  auto surface = read_vtp(dir / "box.vtp");
  ASSERT_EQ(surface->GetNumberOfPoints(), 8);
  EXPECT_EQ(surface->GetNumberOfPolys(), 12);
  EXPECT_EQ(surface->GetNumberOfLines(), 0);
  // Vertex 7 = (1, 2, 3): a quarter turn about z takes it to (-2, 1, 3), then +10 in x.
  double x[3];
  surface->GetPoint(7, x);
  EXPECT_NEAR(x[0], 8.0, 1e-12);
  EXPECT_NEAR(x[1], 1.0, 1e-12);
  EXPECT_NEAR(x[2], 3.0, 1e-12);
  vtkNew<vtkIdList> ids;
  surface->GetCellPoints(11, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 3);
  EXPECT_EQ(ids->GetId(1), 7);
  expect_array(surface->GetCellData()->GetArray("contact_pressure"), 1, pressure);
}

TEST(SurfaceFrame, SegmentsBecomeLinesWithPointData) {
  const auto dir = scratch_dir();
  const geometry::SurfaceCells body{{{0, 0, 0}, {1, 0, 0}, {2, 1, 0}}, {{0, 1}, {1, 2}}};
  const std::vector<double> gap{0.0, 0.5, 1.0};
  write_surface(dir / "die.vtp", body, {}, {{}, {{"gap", 1, gap}}});
  auto surface = read_vtp(dir / "die.vtp");
  EXPECT_EQ(surface->GetNumberOfLines(), 2);
  EXPECT_EQ(surface->GetNumberOfPolys(), 0);
  expect_array(surface->GetPointData()->GetArray("gap"), 1, gap);
}

TEST(SurfaceFrame, RefusesBadCellsAndNaNData) {
  const auto dir = scratch_dir();
  const geometry::SurfaceCells out_of_range{{{0, 0, 0}, {1, 0, 0}}, {{0, 2}}};
  EXPECT_THROW(write_surface(dir / "a.vtp", out_of_range, {}), std::invalid_argument);
  const geometry::SurfaceCells mixed{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1}, {0, 1, 2}}};
  EXPECT_THROW(write_surface(dir / "a.vtp", mixed, {}), std::invalid_argument);
  const geometry::SurfaceCells segment{{{0, 0, 0}, {1, 0, 0}}, {{0, 1}}};
  const std::vector<double> nan{std::nan("")};
  try {
    write_surface(dir / "a.vtp", segment, {}, {{{"contact_pressure", 1, nan}}, {}});
    FAIL() << "expected NonFiniteError";
  } catch (const NonFiniteError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'contact_pressure' is nan at cell 0"));
  }
  EXPECT_TRUE(file_names(dir).empty());
}

// The DataSet lines of a .pvd as (timestep, part, file).
std::vector<std::tuple<double, int, std::string>> pvd_entries(const std::filesystem::path& pvd) {
  const std::string text = read_text(pvd);
  const std::regex dataset(
      R"re(<DataSet timestep="([^"]+)" part="(\d+)" name="[^"]*" file="([^"]+)"/>)re");
  std::vector<std::tuple<double, int, std::string>> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset);
       it != std::sregex_iterator(); ++it)
    out.emplace_back(std::stod((*it)[1]), std::stoi((*it)[2]), (*it)[3]);
  EXPECT_THAT(text, HasSubstr("</VTKFile>"));
  return out;
}

class FrameSeriesTest : public ::testing::Test {
 protected:
  FrameSeriesTest() {
    auto box = std::make_shared<test::BoxTarget>(geometry::Vec3(0, 0, 1), geometry::Vec3(1, 1, 2));
    box->set_motion(geometry::make_constant_velocity({0, 0, -1}));
    targets_.push_back({"upper die", box});
  }
  std::vector<FieldView> fields() const {
    auto f = particles_.fields();
    f.push_back({"position", 3, particles_.position});
    return f;
  }
  std::vector<Target> targets_;
  Particles particles_ = four_particles();
};

TEST_F(FrameSeriesTest, ListsEachFramesParticlesAndTargetsAsParts) {
  const auto dir = scratch_dir();
  FrameSeries series(dir, targets_);
  EXPECT_TRUE(pvd_entries(series.pvd_path()).empty());  // valid and empty before any frame
  const std::vector<double> times{0.0, 0.25, 0.5};
  for (double t : times) series.write_frame(t, fields());
  ASSERT_EQ(series.frame_count(), 3u);

  const auto entries = pvd_entries(dir / "series.pvd");
  ASSERT_EQ(entries.size(), 6u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(entries[2 * f], std::make_tuple(times[f], 0, series.particle_file(f)));
    EXPECT_EQ(entries[2 * f + 1], std::make_tuple(times[f], 1, series.target_file(0, f)));
    auto grid = read_vtu(dir / series.particle_file(f));
    EXPECT_EQ(grid->GetNumberOfPoints(), 4);
    EXPECT_EQ(grid->GetPointData()->GetNumberOfArrays(), 3);  // position is the points
    auto surface = read_vtp(dir / series.target_file(0, f));
    double x[3];
    surface->GetPoint(0, x);  // body vertex (0, 0, 1), moving down at 1 m/s
    EXPECT_NEAR(x[2], 1.0 - times[f], 1e-12);
  }
  EXPECT_EQ(series.particle_file(2), "frames/particles_000002.vtu");
  EXPECT_EQ(series.target_file(0, 2), "frames/target_upper_die_000002.vtp");
  EXPECT_THAT(read_text(dir / "series.pvd"), HasSubstr("name=\"upper die\""));
}

TEST_F(FrameSeriesTest, AFrameWithNaNIsNotListed) {
  const auto dir = scratch_dir();
  FrameSeries series(dir, targets_);
  series.write_frame(0.0, fields());
  particles_.von_mises[1] = std::nan("");
  EXPECT_THROW(series.write_frame(0.1, fields()), NonFiniteError);
  EXPECT_EQ(series.frame_count(), 1u);
  EXPECT_EQ(pvd_entries(dir / "series.pvd").size(), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir / series.particle_file(1)));
}

TEST_F(FrameSeriesTest, RefusesTimesThatDoNotIncreaseAndFramesWithoutPositions) {
  const auto dir = scratch_dir();
  FrameSeries series(dir, targets_);
  series.write_frame(1.0, fields());
  EXPECT_THROW(series.write_frame(1.0, fields()), std::invalid_argument);
  EXPECT_THROW(series.write_frame(std::nan(""), fields()), NonFiniteError);
  EXPECT_THROW(series.write_frame(2.0, particles_.fields()), std::invalid_argument);
  const std::vector<SurfaceData> two_targets(2);
  EXPECT_THROW(series.write_frame(2.0, fields(), two_targets), std::invalid_argument);
  EXPECT_EQ(pvd_entries(dir / "series.pvd").size(), 2u);
}

// A new run in a folder an earlier, longer run wrote: the earlier frames go (a run's last
// frame in frames/ is then its own), a resumed run keeps those before its checkpoint, and
// files that are not frames stay.
TEST_F(FrameSeriesTest, AnEarlierRunsFramesBeyondThisRunsAreRemoved) {
  const auto dir = scratch_dir();
  {
    FrameSeries earlier(dir, targets_);
    for (double t : {0.0, 0.1, 0.2, 0.3}) earlier.write_frame(t, fields());
  }
  std::filesystem::create_directories(dir / "frames");
  for (const char* other : {"frames/notes.txt", "frames/particles_final.vtu", "frames/particles_000009.vtk"})
    std::ofstream(dir / other) << "kept\n";
  {
    FrameSeries resumed(dir, targets_, {0.0, 0.1});  // resumed after its second frame
    EXPECT_TRUE(std::filesystem::exists(dir / resumed.particle_file(1)));
    EXPECT_TRUE(std::filesystem::exists(dir / resumed.target_file(0, 1)));
    EXPECT_FALSE(std::filesystem::exists(dir / resumed.particle_file(2)));
    EXPECT_FALSE(std::filesystem::exists(dir / resumed.target_file(0, 3)));
  }
  FrameSeries fresh(dir, targets_);
  fresh.write_frame(0.0, fields());
  EXPECT_THAT(file_names(dir / "frames"),
              ::testing::UnorderedElementsAre("notes.txt", "particles_final.vtu", "particles_000009.vtk",
                                              "particles_000000.vtu", "target_upper_die_000000.vtp"));
}

// A distributed run's frame: each rank's piece, one of them empty, and the .pvtu that makes
// them one data set for ParaView, with every array in the pieces' order.
TEST_F(FrameSeriesTest, PiecesOfEveryRankAreOneDataSet) {
  const auto dir = scratch_dir();
  FrameSeries series(dir, targets_, {}, 3);
  const std::vector<std::pair<std::size_t, std::size_t>> ranges{{0, 1}, {1, 1}, {1, 4}};  // rank 1 has none
  const auto piece = [&](std::size_t begin, std::size_t end) {
    std::vector<FieldView> out;
    for (const FieldView& f : fields()) {
      const auto c = static_cast<std::size_t>(f.components);
      out.push_back({f.name, f.components, f.values.subspan(begin * c, (end - begin) * c)});
    }
    return out;
  };
  for (const double t : {0.0, 0.5}) {
    for (int r = 0; r < 3; ++r)
      FrameSeries::write_piece(dir, series.frame_count(), r, piece(ranges[r].first, ranges[r].second));
    series.write_frame_of_pieces(t, fields());
  }
  EXPECT_THROW(series.write_frame(1.0, fields()), std::logic_error);  // pieces are written as pieces
  EXPECT_EQ(series.particle_file(1), "frames/particles_000001.pvtu");
  EXPECT_EQ(FrameSeries::piece_file(1, 2), "frames/particles_000001_r2.vtu");
  const auto entries = pvd_entries(dir / "series.pvd");
  ASSERT_EQ(entries.size(), 4u);
  EXPECT_EQ(entries[2], std::make_tuple(0.5, 0, std::string("frames/particles_000001.pvtu")));

  vtkNew<vtkXMLPUnstructuredGridReader> reader;
  reader->SetFileName((dir / series.particle_file(1)).c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfPoints(), 4);
  EXPECT_EQ(grid->GetNumberOfCells(), 4);  // a vertex per particle
  expect_array(grid->GetPoints()->GetData(), 3, particles_.position);
  expect_array(grid->GetPointData()->GetArray("velocity"), 3, particles_.velocity);
  expect_array(grid->GetPointData()->GetArray("von_mises"), 1, particles_.von_mises);
  expect_array(grid->GetPointData()->GetArray("stress"), 9, particles_.stress);
  EXPECT_STREQ(grid->GetPointData()->GetVectors()->GetName(), "velocity");
  EXPECT_STREQ(grid->GetPointData()->GetTensors()->GetName(), "stress");
}

// A run resumed on another number of ranks lists the frames before its checkpoint as they
// are on disk and removes the pieces of the frames it writes again.
TEST_F(FrameSeriesTest, AResumedRunKeepsTheEarlierRunsKindOfFrame) {
  const auto dir = scratch_dir();
  {
    FrameSeries earlier(dir, targets_, {}, 2);  // two ranks, three frames
    for (const double t : {0.0, 0.1, 0.2}) {
      for (int r = 0; r < 2; ++r) FrameSeries::write_piece(dir, earlier.frame_count(), r, fields());
      earlier.write_frame_of_pieces(t, fields());
    }
  }
  FrameSeries resumed(dir, targets_, {0.0, 0.1});  // one process, from the checkpoint after frame 1
  resumed.write_frame(0.2, fields());
  const auto entries = pvd_entries(dir / "series.pvd");
  ASSERT_EQ(entries.size(), 6u);
  EXPECT_EQ(std::get<2>(entries[0]), "frames/particles_000000.pvtu");
  EXPECT_EQ(std::get<2>(entries[2]), "frames/particles_000001.pvtu");
  EXPECT_EQ(std::get<2>(entries[4]), "frames/particles_000002.vtu");
  EXPECT_THAT(file_names(dir / "frames"),
              ::testing::UnorderedElementsAre(
                  "particles_000000.pvtu", "particles_000000_r0.vtu", "particles_000000_r1.vtu",
                  "particles_000001.pvtu", "particles_000001_r0.vtu", "particles_000001_r1.vtu",
                  "particles_000002.vtu", "target_upper_die_000000.vtp", "target_upper_die_000001.vtp",
                  "target_upper_die_000002.vtp"));
}

TEST_F(FrameSeriesTest, TargetNamesThatShareAFileNameAreRefusedUpFront) {
  targets_.push_back({"upper_die", targets_[0].surface});
  EXPECT_THROW(FrameSeries(scratch_dir(), targets_), std::invalid_argument);
}

}  // namespace
}  // namespace anvil::output
