// `flatcut flatten`: the metrics it writes are what their definitions give on the pattern it writes,
// recomputed here from the file alone (outline crossings and overlap share included), and the cuts
// lower the distortion (the paper's Fig. 8).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>
#include <set>
#include <sstream>

#include "core/io/mesh_reader.h"

namespace {

nlohmann::json flatten_document(const std::string& mesh, const std::string& options) {
  // ctest runs each test in a process of its own, in parallel: name the file after both.
  static int calls = 0;
  const auto out = std::filesystem::temp_directory_path() /
                   ("flatcut_cli_flatten_" + std::to_string(getpid()) + "_" + std::to_string(++calls) + ".json");
  const std::string command = std::string(FLATCUT_CLI) + " flatten " + mesh + " -o " + out.string() + " " + options + " 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 0) << command;
  std::ifstream file(out);
  nlohmann::json document = nlohmann::json::parse(file);
  std::filesystem::remove(out);
  return document;
}

const std::string hemisphere = std::string(FLATCUT_TEST_DATA) + "/hemisphere.off";

TEST(CliFlatten, ReportedMetricsAreRecomputedFromTheFile) {
  const nlohmann::json doc = flatten_document(hemisphere, "");
  const flatcut::PolygonSoup input = flatcut::read_mesh_file(hemisphere);
  const auto& faces = doc["pattern"]["faces"];
  const auto& uv = doc["pattern"]["vertices"];
  const auto& source = doc["pattern"]["source_vertex"];
  auto p3 = [&](std::size_t v) { return input.positions[source[v].get<std::size_t>()]; };
  double area3 = 0, area_error = 0;
  std::size_t flipped = 0;
  std::set<std::pair<std::size_t, std::size_t>> edges;
  for (const auto& face : faces) {
    const std::size_t a = face[0], b = face[1], c = face[2];
    const auto pa = p3(a), pb = p3(b), pc = p3(c);
    const double ux = pb[0] - pa[0], uy = pb[1] - pa[1], uz = pb[2] - pa[2];
    const double wx = pc[0] - pa[0], wy = pc[1] - pa[1], wz = pc[2] - pa[2];
    const double a3 = 0.5 * std::hypot(uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx);
    const double a2 = 0.5 * ((uv[b][0].get<double>() - uv[a][0].get<double>()) * (uv[c][1].get<double>() - uv[a][1].get<double>()) -
                             (uv[b][1].get<double>() - uv[a][1].get<double>()) * (uv[c][0].get<double>() - uv[a][0].get<double>()));
    flipped += a2 <= 0 ? 1 : 0;
    area3 += a3;
    area_error += std::abs(std::abs(a2) - a3);
    for (auto [x, y] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) edges.insert({std::min(x, y), std::max(x, y)});
  }
  double length3 = 0, length_error = 0;
  for (auto [a, b] : edges) {
    const auto pa = p3(a), pb = p3(b);
    const double l3 = std::hypot(pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]);
    const double l2 = std::hypot(uv[a][0].get<double>() - uv[b][0].get<double>(), uv[a][1].get<double>() - uv[b][1].get<double>());
    length3 += l3;
    length_error += std::abs(l2 - l3);
  }
  EXPECT_NEAR(doc["metrics"]["area_distortion"].get<double>(), area_error / area3, 1e-12);
  EXPECT_NEAR(doc["metrics"]["edge_length_distortion"].get<double>(), length_error / length3, 1e-12);
  EXPECT_EQ(doc["metrics"]["flipped_triangles"].get<std::size_t>(), flipped);
  EXPECT_EQ(flipped, 0u);
  EXPECT_EQ(doc["pattern"]["units"], "mm");
}

TEST(CliFlatten, OutlineCrossingsAreRecomputedFromTheFile) {
  // The cow's pattern, whose flaps lie over the rest in places (README): every pair of outline edges
  // of one piece, tested by brute force.
  const nlohmann::json doc = flatten_document(std::string(FLATCUT_TEST_DATA) + "/cow.obj", "");
  const auto& faces = doc["pattern"]["faces"];
  const auto& piece = doc["pattern"]["piece"];
  const auto& uv = doc["pattern"]["vertices"];
  std::map<std::pair<std::size_t, std::size_t>, std::pair<int, std::size_t>> edge_uses;  // uses, piece
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t a = faces[f][k], b = faces[f][(k + 1) % 3];
      auto& use = edge_uses[{std::min(a, b), std::max(a, b)}];
      ++use.first;
      use.second = piece[f];
    }
  }
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::size_t>> outline;
  for (const auto& [edge, use] : edge_uses) {
    if (use.first == 1) outline.push_back({edge, use.second});
  }
  const auto point = [&](std::size_t v) { return std::pair{uv[v][0].get<double>(), uv[v][1].get<double>()}; };
  const auto side = [](std::pair<double, double> p, std::pair<double, double> q, std::pair<double, double> r) {
    return (q.first - p.first) * (r.second - p.second) - (q.second - p.second) * (r.first - p.first);
  };
  std::size_t crossings = 0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    for (std::size_t j = i + 1; j < outline.size(); ++j) {
      const auto [e, e_piece] = outline[i];
      const auto [g, g_piece] = outline[j];
      if (e_piece != g_piece || e.first == g.first || e.first == g.second || e.second == g.first || e.second == g.second) continue;
      const double c = side(point(e.first), point(e.second), point(g.first)), d = side(point(e.first), point(e.second), point(g.second));
      const double a = side(point(g.first), point(g.second), point(e.first)), b = side(point(g.first), point(g.second), point(e.second));
      if (c * d < 0 && a * b < 0) ++crossings;
    }
  }
  EXPECT_EQ(doc["metrics"]["outline_crossings"].get<std::size_t>(), crossings);
}

TEST(CliFlatten, OverlapShareIsRecomputedFromTheFile) {
  // The cow's pattern: every pair of faces of one piece that share no vertex, their triangles
  // intersected by clipping one against the other's three edges, by brute force.
  const nlohmann::json doc = flatten_document(std::string(FLATCUT_TEST_DATA) + "/cow.obj", "");
  const auto& faces = doc["pattern"]["faces"];
  const auto& piece = doc["pattern"]["piece"];
  const auto& uv = doc["pattern"]["vertices"];
  using Point = std::array<double, 2>;
  const auto corner = [&](std::size_t f, std::size_t k) { return Point{uv[faces[f][k].get<std::size_t>()][0].get<double>(), uv[faces[f][k].get<std::size_t>()][1].get<double>()}; };
  const auto cross = [](Point p, Point q, Point r) { return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]); };
  std::vector<std::array<Point, 3>> triangle(faces.size());
  std::vector<std::array<double, 4>> box(faces.size());
  double total = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) triangle[f][k] = corner(f, k);
    const auto& t = triangle[f];
    box[f] = {std::min({t[0][0], t[1][0], t[2][0]}), std::max({t[0][0], t[1][0], t[2][0]}),
              std::min({t[0][1], t[1][1], t[2][1]}), std::max({t[0][1], t[1][1], t[2][1]})};
    total += 0.5 * std::abs(cross(t[0], t[1], t[2]));
  }
  double shared = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t g = f + 1; g < faces.size(); ++g) {
      if (piece[f] != piece[g] || box[f][1] <= box[g][0] || box[g][1] <= box[f][0] || box[f][3] <= box[g][2] || box[g][3] <= box[f][2]) continue;
      bool shares_vertex = false;
      for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) shares_vertex = shares_vertex || faces[f][i] == faces[g][j];
      }
      if (shares_vertex) continue;
      std::vector<Point> polygon(triangle[f].begin(), triangle[f].end());
      for (std::size_t k = 0; k < 3 && !polygon.empty(); ++k) {
        const Point p = triangle[g][k], q = triangle[g][(k + 1) % 3];
        std::vector<Point> kept;
        for (std::size_t i = 0; i < polygon.size(); ++i) {
          const Point a = polygon[i], b = polygon[(i + 1) % polygon.size()];
          const double sa = cross(p, q, a), sb = cross(p, q, b);
          if (sa >= 0) kept.push_back(a);
          if ((sa >= 0) != (sb >= 0)) kept.push_back({a[0] + sa / (sa - sb) * (b[0] - a[0]), a[1] + sa / (sa - sb) * (b[1] - a[1])});
        }
        polygon = kept;
      }
      double twice = 0.0;
      for (std::size_t i = 0; i < polygon.size(); ++i) twice += polygon[i][0] * polygon[(i + 1) % polygon.size()][1] - polygon[i][1] * polygon[(i + 1) % polygon.size()][0];
      shared += 0.5 * std::abs(twice);
    }
  }
  EXPECT_GT(shared, 0.0);  // README: small overlaps are left
  EXPECT_NEAR(doc["metrics"]["overlap_share"].get<double>(), shared / total, 1e-9);
}

TEST(CliFlatten, CutsLowerTheHemispheresDistortion) {
  // Fig. 8: the same surface with only the cuts a disk needs (none: it is one) and with the paper's.
  const nlohmann::json uncut = flatten_document(hemisphere, "--strategy flips --max-flip-cuts 0");
  const nlohmann::json cut = flatten_document(hemisphere, "");
  EXPECT_TRUE(uncut["seams"]["paths"].empty());
  EXPECT_FALSE(cut["seams"]["paths"].empty());
  EXPECT_LT(cut["metrics"]["area_distortion"].get<double>(), 0.6 * uncut["metrics"]["area_distortion"].get<double>());
  EXPECT_LT(cut["metrics"]["edge_length_distortion"].get<double>(), 0.6 * uncut["metrics"]["edge_length_distortion"].get<double>());
}

// Seams from a file: a JSON array of paths (ids and [x, y, z] points) reads as the text form does; an
// unreadable file or other JSON is a usage error (exit 2).
TEST(CliFlatten, SeamsAreReadFromAJsonFile) {
  const auto seams = std::filesystem::temp_directory_path() / ("flatcut_cli_seams_" + std::to_string(getpid()) + ".json");
  std::ofstream(seams) << "[[0, 5, 9], [[0.0, 0.0, 1.0], 12]]\n";
  const nlohmann::json from_file = flatten_document(hemisphere, "--no-auto-cuts --seams " + seams.string());
  const nlohmann::json from_text = flatten_document(hemisphere, "--no-auto-cuts --seams '0,5,9;0:0:1,12'");
  EXPECT_EQ(from_file["params"]["seams"], "0,5,9;0:0:1,12");
  EXPECT_EQ(from_file["seams"], from_text["seams"]);
  std::ofstream(seams) << "{\"paths\": 1}\n";
  const std::string other = std::string(FLATCUT_CLI) + " flatten " + hemisphere + " -o /dev/null --seams " + seams.string() + " 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(other.c_str())), 2);
  std::filesystem::remove(seams);
  const std::string missing = std::string(FLATCUT_CLI) + " flatten " + hemisphere + " -o /dev/null --seams @/nonexistent 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(missing.c_str())), 2);
}

// Re-flattening (--seams-from result --seams-result FILE): the hemisphere's result, read back, cuts the
// same hemisphere raised to twice its height into the same pieces along the same seams; a result file
// that is not one, exit 3.
TEST(CliFlatten, AnEarlierResultsSeamsCutTheEditedMeshAgain) {
  const auto folder = std::filesystem::temp_directory_path() / ("flatcut_cli_earlier_" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const std::string earlier = (folder / "earlier.json").string(), raised = (folder / "raised.off").string();
  const std::string command = std::string(FLATCUT_CLI) + " flatten " + hemisphere + " -o " + earlier + " 2>/dev/null";
  ASSERT_EQ(WEXITSTATUS(std::system(command.c_str())), 0);
  std::ifstream earlier_file(earlier);
  const nlohmann::json first = nlohmann::json::parse(earlier_file);
  // The OFF file with every z doubled.
  {
    std::ifstream in(hemisphere);
    std::ofstream out(raised);
    std::string line;
    std::getline(in, line);
    out << line << '\n';
    std::getline(in, line);
    out << line << '\n';
    std::size_t vertices = std::stoul(line);
    for (std::size_t v = 0; v < vertices && std::getline(in, line); ++v) {
      double x, y, z;
      std::istringstream(line) >> x >> y >> z;
      out << x << ' ' << y << ' ' << 2 * z << '\n';
    }
    while (std::getline(in, line)) out << line << '\n';
  }
  const nlohmann::json again = flatten_document(raised, "--seams-from result --seams-result " + earlier);
  EXPECT_EQ(again["seams"]["edges"], first["seams"]["edges"]);
  EXPECT_EQ(again["pattern"]["piece"], first["pattern"]["piece"]);
  EXPECT_EQ(again["params"]["seams_result"], earlier);
  EXPECT_NE(again["metrics"]["area_distortion"], first["metrics"]["area_distortion"]);
  const std::string not_a_result = std::string(FLATCUT_CLI) + " flatten " + hemisphere + " -o " + (folder / "x.json").string() +
                                   " --seams-from result --seams-result " + hemisphere + " 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(not_a_result.c_str())), 3);
  std::filesystem::remove_all(folder);
}

}  // namespace
