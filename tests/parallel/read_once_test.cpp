// Run under mpirun on 3 ranks (tests/parallel/CMakeLists.txt): a mesh is read by rank 0
// alone, every rank builds the same target and the same body from what it receives, and a
// file rank 0 cannot use is one error, word for word the same, on every rank.
//
// Every test makes its collective calls before it asserts, so that a failing rank does not
// leave the others waiting.
#include "anvil/geometry/mesh_import.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/scene/scene.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

namespace anvil {
namespace {

const parallel::Comm& comm() { return parallel::world(); }

parallel::Bytes as_bytes(const std::string& s) {
  parallel::Bytes b(s.size());
  std::memcpy(b.data(), s.data(), s.size());
  return b;
}

// Rank 0's bytes, as every rank compares them with its own.
bool same_as_root(const parallel::Bytes& mine) {
  const parallel::Bytes root = comm().broadcast(mine);
  return !comm().any(root != mine);
}

TEST(ReadOnRoot, RunsOnThreeRanks) { EXPECT_EQ(comm().size(), 3) << "run this test under mpirun -np 3"; }

TEST(ReadOnRoot, OnlyRankZeroReadsAndEveryRankGetsItsBytes) {
  std::uint64_t reads = 0;
  const parallel::Bytes got = parallel::read_on_root(comm(), [&] {
    ++reads;
    return as_bytes(fmt::format("read by rank {}", comm().rank()));
  });
  const std::uint64_t all_reads = comm().sum(reads);
  EXPECT_EQ(all_reads, 1u);
  EXPECT_EQ(got, as_bytes("read by rank 0"));
  if (comm().root()) {
    EXPECT_EQ(reads, 1u);
  }
}

TEST(ReadOnRoot, AFailureReachesEveryRankWithItsMessage) {
  std::string message;
  bool own_type = false;
  try {
    parallel::read_on_root(comm(), []() -> parallel::Bytes {
      throw geometry::GeometryError("part.stl: not a mesh; export it again");
    });
  } catch (const geometry::GeometryError& e) {
    own_type = true;
    message = e.what();
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  // The exchange after a failure finds no message left over from it.
  const parallel::Bytes next = parallel::read_on_root(comm(), [] { return as_bytes("next"); });
  const bool messages_agree = same_as_root(as_bytes(message));
  EXPECT_EQ(message, "part.stl: not a mesh; export it again");
  EXPECT_EQ(own_type, comm().root()) << "rank 0 rethrows its own exception";
  EXPECT_TRUE(messages_agree);
  EXPECT_EQ(next, as_bytes("next"));
}

// A 3-D scene whose body is filled from a mesh and whose target is a mesh.
std::string mesh_scene(const std::string& target_file) {
  return fmt::format(R"(name: read_once
dimension: 3
units: mm
time: {{end: 1.0e-6}}
output: {{interval: 1.0e-6}}
materials:
  copper:
    density: 8930
    shear_modulus: 47.0e9
    eos: {{type: mie_gruneisen, c0: 3940, s: 1.49, gamma0: 1.96}}
    strength: {{type: perfectly_plastic, yield_stress: 250.0e6}}
bodies:
  ball:
    material: copper
    shape: {{type: mesh, file: ../meshes/sphere.obj, units: mm, translation: [0, 60, 0]}}
    spacing: 10
    velocity: [0, -100, 0]
targets:
  anvil:
    shape: {{type: mesh, file: {}, units: mm}}
effects:
  energy: true
  contact: true
)",
                     target_file);
}

const std::filesystem::path scene_file = std::filesystem::path(ANVIL_SOURCE_DIR) / "cases" / "read_once.yaml";

TEST(ReadOnRoot, EveryRankBuildsTheSameBodyAndTarget) {
  const scene::Scene s = scene::load_scene_text(mesh_scene("../meshes/flat_anvil.stl"), scene_file);
  parallel::Bytes mine;
  std::size_t particles = 0, answers = 0;
  if (!s.config.bodies.empty() && !s.config.targets.empty()) {
    const BodyParticles& ball = s.config.bodies.front();
    particles = ball.positions.size();
    for (const Vec3& x : ball.positions) {
      parallel::append(mine, x.data(), 3);
      if (const auto hit = s.config.targets.front().surface->closest(x, 0.0)) {
        ++answers;
        parallel::append(mine, hit->point.data(), 3);
        parallel::append(mine, hit->normal.data(), 3);
        parallel::append(mine, hit->signed_distance);
        parallel::append(mine, hit->face);
      }
    }
  }
  const bool same = same_as_root(mine);
  EXPECT_GT(particles, 300u);  // a ball of radius 5 spacings
  EXPECT_EQ(answers, particles);
  EXPECT_TRUE(same) << "a rank's particles or target answers differ from rank 0's";
}

TEST(ReadOnRoot, AMeshRankZeroCannotReadIsOneErrorOnEveryRank) {
  // Rank 0 writes the broken file; the others learn its name from it.
  std::string broken;
  if (comm().root()) {
    broken = (std::filesystem::temp_directory_path() / fmt::format("anvil_read_once_{}.stl", ::getpid())).string();
    std::ofstream(broken) << "solid part\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 zero\n";
  }
  broken = comm().broadcast(broken);
  std::string message;
  try {
    scene::load_scene_text(mesh_scene(broken), scene_file);
  } catch (const scene::InputError& e) {
    message = e.what();
  }
  const bool same = same_as_root(as_bytes(message));
  if (comm().root()) std::filesystem::remove(broken);
  EXPECT_NE(message.find(broken), std::string::npos) << message;
  EXPECT_NE(message.find("targets.anvil"), std::string::npos) << message;
  EXPECT_TRUE(same) << "rank " << comm().rank() << " said: " << message;
}

}  // namespace
}  // namespace anvil

int main(int argc, char** argv) {
  anvil::parallel::Session mpi(argc, argv);
  testing::InitGoogleTest(&argc, argv);
  // Every rank prints its own results; each rank's verdict counts.
  const bool failed = RUN_ALL_TESTS() != 0;
  return anvil::parallel::world().any(failed) ? 1 : 0;
}
