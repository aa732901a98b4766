// `flatcut cut` as a script calls it: the result document and the exit codes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <set>
#include <string>

namespace {

int run(const std::string& arguments) {
  const int status = std::system((std::string(FLATCUT_CLI) + " " + arguments + " 2>/dev/null").c_str());
  return WEXITSTATUS(status);
}

std::string data(const char* file) { return std::string(FLATCUT_TEST_DATA) + "/" + file; }

nlohmann::json cut_document(const std::string& mesh, const std::string& options = "") {
  // ctest runs each test in a process of its own, in parallel: name the file after both.
  static int calls = 0;
  const auto out = std::filesystem::temp_directory_path() /
                   ("flatcut_cli_cut_" + std::to_string(getpid()) + "_" + std::to_string(++calls) + ".json");
  EXPECT_EQ(run("cut " + mesh + " -o " + out.string() + " " + options), 0);
  std::ifstream file(out);
  nlohmann::json document = nlohmann::json::parse(file);
  std::filesystem::remove(out);
  return document;
}

// Undirected edges of an OBJ file's triangles, in its 0-based numbering.
std::set<std::pair<int, int>> obj_edges(const std::string& path) {
  std::ifstream file(path);
  std::set<std::pair<int, int>> edges;
  for (std::string line; std::getline(file, line);) {
    if (!line.starts_with("f ")) continue;
    int a = 0, b = 0, c = 0;
    std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c);
    for (auto [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) edges.insert({std::min(p, q) - 1, std::max(p, q) - 1});
  }
  return edges;
}

TEST(CliCut, WritesTheResultDocumentInTheUsersNumbering) {
  const nlohmann::json doc = cut_document(data("cow.obj"));
  EXPECT_EQ(doc["format"], "flatcut.result/1");
  EXPECT_EQ(doc["input"]["file_vertices"], 2903);
  EXPECT_EQ(doc["input"]["faces"], 5804);
  EXPECT_EQ(doc["params"]["epsilon_ratio"], 0.8);
  EXPECT_EQ(doc["params"]["map"], "adaptive");
  EXPECT_NEAR(doc["curvature"]["epsilon"].get<double>(), 0.8 * doc["curvature"]["kappa_max"].get<double>(), 1e-9);
  // Seams are edges of the input file.
  const auto edges = obj_edges(data("cow.obj"));
  ASSERT_FALSE(doc["seams"]["edges"].empty());
  for (const auto& edge : doc["seams"]["edges"]) {
    EXPECT_TRUE(edges.count({edge[0].get<int>(), edge[1].get<int>()})) << edge.dump();
  }
  EXPECT_GT(doc["seams"]["length"].get<double>(), 0.0);
  // Pattern face k is input face k, corner by corner, through source_vertex.
  const auto& faces = doc["pattern"]["faces"];
  const auto& source = doc["pattern"]["source_vertex"];
  ASSERT_EQ(faces.size(), 5804u);
  std::ifstream obj(data("cow.obj"));
  std::size_t face = 0;
  for (std::string line; std::getline(obj, line);) {
    if (!line.starts_with("f ")) continue;
    int a = 0, b = 0, c = 0;
    std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c);
    std::set<int> expected = {a - 1, b - 1, c - 1};
    std::set<int> got;
    for (const auto& corner : faces[face]) got.insert(source[corner.get<std::size_t>()].get<int>());
    EXPECT_EQ(got, expected) << "face " << face;
    ++face;
  }
  EXPECT_EQ(doc["pattern"]["pieces"].size(), 1u);
  EXPECT_EQ(doc["pattern"]["pieces"][0]["euler_characteristic"], 1);
  for (const char* stage : {"load", "curvature", "map", "cut", "total"}) EXPECT_TRUE(doc["timings_ms"].contains(stage));
}

TEST(CliCut, TakesTheCuttingOptions) {
  const nlohmann::json doc = cut_document(data("cube.obj"), "--epsilon-ratio 0.5 --map exact");
  EXPECT_EQ(doc["params"]["epsilon_ratio"], 0.5);
  EXPECT_EQ(doc["params"]["map"], "exact");
  EXPECT_EQ(doc["curvature"]["candidates"].size(), 8u);
  const nlohmann::json absolute = cut_document(data("cube.obj"), "--epsilon 1e9");
  EXPECT_TRUE(absolute["curvature"]["candidates"].empty());
}

TEST(CliCut, ExitCodes) {
  EXPECT_EQ(run("cut " + data("cow.obj")), 2);  // no -o
  EXPECT_EQ(run("cut " + data("cow.obj") + " -o /dev/null --map fast"), 2);
  EXPECT_EQ(run("cut " + data("cow.obj") + " -o /dev/null --epsilon-ratio 2"), 2);
  EXPECT_EQ(run("cut --help"), 0);
  const auto bad = std::filesystem::temp_directory_path() / "flatcut_cli_cut_exit_codes.off";
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  EXPECT_EQ(run("cut " + bad.string() + " -o /dev/null"), 3);
  std::filesystem::remove(bad);
}

}  // namespace
