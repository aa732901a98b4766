// The command-line tool as a script calls it: exit codes and output of `flatcut info`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct CliRun {
  int exit_code;
  std::string out;
};

CliRun run(const std::string& arguments) {
  // Unless the caller redirects stderr itself, it is read together with stdout.
  const bool own_redirect = arguments.find("2>") != std::string::npos;
  const std::string command = std::string(FLATCUT_CLI) + " " + arguments + (own_redirect ? "" : " 2>&1");
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

std::string data(const char* file) { return std::string(FLATCUT_TEST_DATA) + "/" + file; }

TEST(CliInfo, PrintsPiecesDefectsAndRepairs) {
  const CliRun result = run("info " + data("cow.obj"));
  EXPECT_EQ(result.exit_code, 0) << result.out;
  EXPECT_NE(result.out.find("piece 0: V=2904 E=8706 F=5804, boundary loops 0, Euler characteristic 2, genus 0"),
            std::string::npos) << result.out;
  EXPECT_NE(result.out.find("non-manifold-vertex x1: vertex 253 (line 265)"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("split_nonmanifold_vertices"), std::string::npos);
}

TEST(CliInfo, JsonOutputParsesAndCarriesTheRepairs) {
  const CliRun result = run("info --json " + data("Vase.stl") + " 2>/dev/null");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  const auto document = nlohmann::json::parse(result.out);
  EXPECT_EQ(document["format"], "stl");
  EXPECT_EQ(document["vertices"], 5457);
  EXPECT_EQ(document["pieces"][0]["genus"], 0);
  EXPECT_EQ(document["repairs"][0]["kind"], "merged_vertices");
  EXPECT_EQ(document["repairs"][0]["count"], 27273);
}

TEST(CliInfo, ReportsTheStatementsItSkipped) {
  const auto path = std::filesystem::temp_directory_path() / "flatcut_cli_info_skipped.obj";
  std::ofstream(path) << "v 0 0 0\nvv 1 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvv 0 0 0\nf 1 2 3\n";
  const CliRun text = run("info " + path.string());
  EXPECT_EQ(text.exit_code, 0) << text.out;
  EXPECT_NE(text.out.find("'vv' x2, first on line 2"), std::string::npos) << text.out;
  const CliRun json = run("info --json " + path.string() + " 2>/dev/null");
  ASSERT_EQ(json.exit_code, 0) << json.out;
  const auto skipped = nlohmann::json::parse(json.out)["skipped_statements"];
  EXPECT_EQ(skipped, nlohmann::json::parse(R"([{"keyword": "vv", "count": 2, "first_line": 2}, {"keyword": "vt", "count": 1, "first_line": 5}])"));
  std::filesystem::remove(path);
}

TEST(CliInfo, ExitsThreeOnBadInputNamingTheLine) {
  const auto path = std::filesystem::temp_directory_path() / "flatcut_cli_info_bad.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n";
  CliRun result = run("info " + path.string());
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_NE(result.out.find("line 4: vertex index 0"), std::string::npos) << result.out;
  result = run("info --json " + path.string() + " 2>/dev/null");
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_EQ(nlohmann::json::parse(result.out)["error"]["code"], "parse-error");
  result = run("info --strict " + data("cow.obj"));
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_NE(result.out.find("vertex 253 (line 265) joins 2 separate fans"), std::string::npos) << result.out;
  std::filesystem::remove(path);
}

TEST(CliInfo, ExitsTwoOnUsageErrors) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  EXPECT_EQ(run("info").exit_code, 2);
  EXPECT_EQ(run("info --max-faces zero " + data("cube.obj")).exit_code, 2);
  EXPECT_EQ(run("info --bogus " + data("cube.obj")).exit_code, 2);
  const CliRun help = run("info --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--[no-]strict"), std::string::npos);
  EXPECT_NE(help.out.find("--max-faces N"), std::string::npos);
}

}  // namespace
