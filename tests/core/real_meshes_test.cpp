// The developer mesh set, copied into tests/data (all but cylinder.obj, whose licence keeps it out):
// every file reads with the counts the set's README gives and the defective ones are repaired as listed
// there.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <numeric>
#include <set>

#include "core/io/mesh_reader.h"
#include "core/mesh/intake.h"
#include "intake_report.h"

namespace flatcut {
namespace {

using testing::find_repair;

struct Expected {
  const char* file;
  std::uint64_t file_vertices, file_faces;
  std::size_t components;
  std::uint32_t boundary_loops;     // summed over the components
  std::int64_t euler_characteristic;  // summed
  std::int64_t genus_of_largest;
};

// From the developer set's README (tests/data/README.md names the sources); STL counts are the welded ones, and the cow's and beetle's χ are
// those of the repaired mesh (the README's χ=1 for the cow counts the pinched vertex once).
const Expected shared_meshes[] = {
    {"cow.obj", 2903, 5804, 1, 0, 2, 0},
    {"spot.obj", 2930, 5856, 1, 0, 2, 0},
    {"fertility.off", 4494, 9000, 1, 0, -6, 4},
    {"cube.obj", 8, 12, 1, 0, 2, 0},
    {"camelhead.off", 11381, 22704, 1, 1, 1, 0},
    {"snail.obj", 871, 1653, 1, 1, 1, 0},
    {"hemisphere.off", 1861, 3600, 1, 1, 1, 0},
    {"beetle.off", 19887, 38656, 1, 11, -9, 0},
    {"nefertiti.off", 4565, 8992, 1, 1, 1, 0},
    {"tshirt.obj", 2799, 5483, 1, 4, -2, 0},
    {"turbineblade.ply", 99519, 199034, 1, 0, 2, 0},
    {"teapot.obj", 3644, 6320, 4, 6, 2, 0},
    {"Vase.stl", 32730, 10910, 1, 0, 2, 0},
};

std::filesystem::path data_dir() { return FLATCUT_TEST_DATA; }

class SharedMesh : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedMesh, ReadsWithTheReadmeCounts) {
  const Expected& expected = GetParam();
  const auto path = data_dir() / expected.file;
  const IntakeResult result = build_mesh(read_mesh_file(path));
  EXPECT_EQ(result.report.input_vertices, expected.file_vertices);
  EXPECT_EQ(result.report.input_faces, expected.file_faces);
  ASSERT_EQ(result.mesh.components.size(), expected.components);
  std::uint32_t loops = 0;
  std::int64_t chi = 0;
  std::size_t largest = 0;
  for (std::size_t i = 0; i < result.mesh.components.size(); ++i) {
    loops += result.mesh.components[i].boundary_loops;
    chi += result.mesh.components[i].euler_characteristic;
    if (result.mesh.components[i].faces > result.mesh.components[largest].faces) largest = i;
  }
  EXPECT_EQ(loops, expected.boundary_loops);
  EXPECT_EQ(chi, expected.euler_characteristic);
  EXPECT_EQ(result.mesh.components[largest].genus, expected.genus_of_largest);
  for (auto v : result.mesh.topology.vertices()) ASSERT_TRUE(result.mesh.topology.is_manifold(v));
}

INSTANTIATE_TEST_SUITE_P(Readme, SharedMesh, ::testing::ValuesIn(shared_meshes),
                         [](const auto& test_info) {
                           std::string name = test_info.param.file;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST(DefectiveMeshes, CowsPinchedVertexIsSplit) {
  const IntakeResult result = build_mesh(read_mesh_file(data_dir() / "cow.obj"));
  const Repair* split = find_repair(result.report, RepairKind::split_nonmanifold_vertices);
  ASSERT_NE(split, nullptr);
  EXPECT_EQ(split->count, 1u);
  EXPECT_EQ(split->elements.vertices, (std::vector<std::uint32_t>{253}));
  EXPECT_EQ(result.mesh.topology.n_vertices(), 2904u);
  EXPECT_EQ(result.mesh.components[0].euler_characteristic, 2);
}

TEST(DefectiveMeshes, TeapotIsWeldedIntoFourPieces) {
  const IntakeResult result = build_mesh(read_mesh_file(data_dir() / "teapot.obj"));
  EXPECT_EQ(find_repair(result.report, RepairKind::merged_vertices)->count, 403u);
  EXPECT_EQ(result.mesh.components.size(), 4u);
  EXPECT_NE(find_repair(result.report, RepairKind::split_nonmanifold_vertices), nullptr);
  EXPECT_EQ(result.mesh.topology.n_faces(), 6320u);
}

// Per face of a triangle soup: its patch, the faces joined to it across edges of exactly two faces.
std::vector<std::uint32_t> patches_of(const PolygonSoup& soup) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint32_t>> faces_at_edge;
  for (std::uint32_t p = 0; p < soup.polygon_count(); ++p) {
    const auto corners = soup.polygon(p);
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const std::int64_t a = corners[k], b = corners[(k + 1) % corners.size()];
      faces_at_edge[{std::min(a, b), std::max(a, b)}].push_back(p);
    }
  }
  std::vector<std::uint32_t> patch(soup.polygon_count());
  std::iota(patch.begin(), patch.end(), 0u);
  auto find = [&](std::uint32_t f) {
    while (patch[f] != f) f = patch[f] = patch[patch[f]];
    return f;
  };
  for (const auto& [edge, faces] : faces_at_edge) {
    if (faces.size() == 2) patch[find(faces[0])] = find(faces[1]);
  }
  for (std::uint32_t f = 0; f < patch.size(); ++f) patch[f] = find(f);
  return patch;
}

TEST(DefectiveMeshes, LongsleevesNonManifoldEdgesAreSplitIntoSheets) {
  const PolygonSoup soup = read_mesh_file(data_dir() / "longsleeve.obj");
  const IntakeResult result = build_mesh(soup);
  const Repair* split = find_repair(result.report, RepairKind::split_nonmanifold_edges);
  ASSERT_NE(split, nullptr);
  EXPECT_EQ(split->count, 94u);
  // Three quads are stored twice, once per diagonal: the second copies go, every other face stays.
  EXPECT_EQ(find_repair(result.report, RepairKind::dropped_duplicate_patches)->count, 6u);
  EXPECT_EQ(result.mesh.topology.n_faces(), 10495u);
  for (auto v : result.mesh.topology.vertices()) ASSERT_TRUE(result.mesh.topology.is_manifold(v));
  // Issue 22: with every face detached at those edges it came out in 25 pieces, 24 of them crumbs;
  // paired into sheets, 11: the garment with all but 105 of the faces, four layers of about 23 faces (where
  // two layers meet the garment along one seam, only one can stay joined to it) and six tabs of 1 to 4
  // faces glued onto the garment where it runs on. Each small piece is one of the file's own patches
  // (faces joined across edges of two faces), not a fragment the split made.
  EXPECT_EQ(result.mesh.components.size(), 11u);
  std::uint32_t largest = 0;
  for (const ComponentInfo& c : result.mesh.components) largest = std::max<std::uint32_t>(largest, c.faces);
  EXPECT_EQ(largest, 10495u - 105u);
  const std::vector<std::uint32_t> patch = patches_of(soup);
  std::map<std::uint32_t, std::set<std::uint32_t>> patches_of_piece;
  std::map<std::uint32_t, std::uint32_t> faces_of_patch, faces_of_piece;
  for (std::uint32_t f = 0; f < patch.size(); ++f) ++faces_of_patch[patch[f]];
  for (std::uint32_t t = 0; t < result.mesh.source_face.size(); ++t) {
    patches_of_piece[result.mesh.face_component[t]].insert(patch[result.mesh.source_face[t]]);
    ++faces_of_piece[result.mesh.face_component[t]];
  }
  for (std::uint32_t piece = 0; piece < result.mesh.components.size(); ++piece) {
    if (faces_of_piece[piece] >= 0.01 * 10501) continue;
    ASSERT_EQ(patches_of_piece[piece].size(), 1u) << "piece " << piece;
    EXPECT_EQ(faces_of_patch[*patches_of_piece[piece].begin()], faces_of_piece[piece]) << "piece " << piece;
  }
  IntakeOptions strict;
  strict.mode = IntakeMode::strict;
  EXPECT_THROW(build_mesh(read_mesh_file(data_dir() / "longsleeve.obj"), strict), InvalidMeshError);
}

TEST(DefectiveMeshes, VaseSoupIsWeldedIntoAClosedGoblet) {
  const IntakeResult result = build_mesh(read_mesh_file(data_dir() / "Vase.stl"));
  EXPECT_EQ(find_repair(result.report, RepairKind::merged_vertices)->count, 27273u);
  EXPECT_EQ(result.mesh.topology.n_vertices(), 5457u);
  ASSERT_EQ(result.mesh.components.size(), 1u);
  EXPECT_EQ(result.mesh.components[0].boundary_loops, 0u);
  EXPECT_EQ(result.mesh.components[0].genus, 0);
}

// The beetle stores vertices 386 and 387 at the positions of 14 and 40, each with a fan of its own
// that meets the other's at a point only: exact welding made two bowties, split back at once; auto
// leaves them apart and reports them, and the surface keeps its eleven loops either way.
TEST(DefectiveMeshes, BeetlesCoincidentVerticesStayApartAndLeaveItsElevenLoops) {
  const IntakeResult kept = build_mesh(read_mesh_file(data_dir() / "beetle.off"));
  EXPECT_EQ(kept.report.coincident_vertices_kept, 2u);
  EXPECT_TRUE(kept.report.repairs.empty());
  EXPECT_EQ(kept.mesh.components[0].boundary_loops, 11u);
  IntakeOptions exact;
  exact.weld = WeldMode::exact;
  const IntakeResult welded = build_mesh(read_mesh_file(data_dir() / "beetle.off"), exact);
  ASSERT_NE(find_repair(welded.report, RepairKind::merged_vertices), nullptr);
  EXPECT_EQ(find_repair(welded.report, RepairKind::merged_vertices)->elements.vertices,
            (std::vector<std::uint32_t>{386, 387}));
  EXPECT_EQ(welded.mesh.components[0].boundary_loops, 11u);
}

}  // namespace
}  // namespace flatcut
