// Files written by another library: OpenMesh 9.0's writers (Debian's libopenmesh), in every format and
// byte order they offer, read back by flatcut's own readers. OpenMesh writes OFF BINARY little-endian,
// as pmp-library does, while the format's description says big-endian (issue 22).
#include <OpenMesh/Core/IO/MeshIO.hh>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "analytic_meshes.h"
#include "core/io/mesh_reader.h"
#include "core/mesh/intake.h"
#include "temporary_folder.h"

namespace flatcut {
namespace {

struct Writing {
  std::string name;  // file name, its extension naming the format
  OpenMesh::IO::Options options;
};

TEST(WrittenByOpenMesh, EveryFormatAndByteOrderReadsBackTheSameMesh) {
  const IntakeResult sphere = build_mesh(testing::icosphere(3).polygon_soup());
  TriMesh mesh = sphere.mesh.topology;
  const testing::TemporaryFolder folder("written-by-openmesh");
  std::filesystem::create_directories(folder);
  using Options = OpenMesh::IO::Options;
  const Writing writings[] = {
      {"ascii.off", Options::Default},
      {"binary.off", Options::Binary},
      {"ascii.ply", Options::Default},
      {"little.ply", Options(Options::Binary) + Options::LSB},
      {"big.ply", Options(Options::Binary) + Options::MSB},
      {"ascii.stl", Options::Default},
      {"binary.stl", Options::Binary},
      {"mesh.obj", Options::Default},
  };
  for (const Writing& writing : writings) {
    const std::filesystem::path path = static_cast<const std::filesystem::path&>(folder) / writing.name;
    ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, path.string(), writing.options)) << writing.name;
    const IntakeResult read = build_mesh(read_mesh_file(path));
    EXPECT_EQ(read.mesh.topology.n_vertices(), mesh.n_vertices()) << writing.name;
    EXPECT_EQ(read.mesh.topology.n_faces(), mesh.n_faces()) << writing.name;
    ASSERT_EQ(read.mesh.components.size(), 1u) << writing.name;
    EXPECT_EQ(read.mesh.components[0].euler_characteristic, 2) << writing.name;
    EXPECT_EQ(read.mesh.components[0].boundary_loops, 0u) << writing.name;
    // Positions as written: in single precision for the binary formats.
    double worst = 0.0;
    for (auto v : read.mesh.topology.vertices()) {
      const auto p = read.mesh.topology.point(v);
      worst = std::max(worst, std::abs((p - TriMesh::Point(p).normalized()).norm()));
    }
    EXPECT_LT(worst, 1e-6) << writing.name;
  }
}

}  // namespace
}  // namespace flatcut
