// The error catalog: one name, status and title per code, and the OpenAPI document listing exactly its
// names. The service can send no code outside it: ApiError, problem_response and JobError take an
// ErrorCode, not a string.
#include "core/errors.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

namespace flatcut {
namespace {

// Lower-case words joined by single hyphens, as in "mesh-too-large".
bool is_kebab_case(std::string_view name) {
  if (name.empty() || name.front() == '-' || name.back() == '-' || name.find("--") != std::string_view::npos)
    return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'; });
}

TEST(ErrorCatalog, EveryCodeHasOneNameStatusAndTitle) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < error_catalog().size(); ++i) {
    const ErrorKind& kind = error_catalog()[i];
    EXPECT_EQ(static_cast<std::size_t>(kind.code), i);
    EXPECT_EQ(&kind_of(kind.code), &kind);
    EXPECT_TRUE(names.insert(kind.name).second) << kind.name;
    EXPECT_TRUE(is_kebab_case(kind.name)) << kind.name;
    EXPECT_GE(kind.http_status, 400) << kind.name;
    EXPECT_LE(kind.http_status, 599) << kind.name;
    EXPECT_FALSE(kind.title.empty()) << kind.name;
    EXPECT_EQ(parse_error_code(kind.name), kind.code);
  }
  EXPECT_EQ(parse_error_code("no-such-code"), std::nullopt);
  EXPECT_EQ(to_string(ErrorCode::parse_error), "parse-error");
  EXPECT_EQ(kind_of(ErrorCode::mesh_too_large).http_status, 413);
  EXPECT_EQ(kind_of(ErrorCode::invalid_mesh).http_status, 422);
}

TEST(ErrorCatalog, OpenApiListsEveryCodeAndNoOther) {
  std::ifstream in(std::filesystem::path(FLATCUT_SOURCE_DIR) / "server/api/openapi.json");
  const nlohmann::json openapi = nlohmann::json::parse(in);
  const auto& listed = openapi.at("components").at("schemas").at("Problem").at("properties").at("code").at("enum");
  std::set<std::string> documented(listed.begin(), listed.end());
  std::set<std::string> catalog;
  for (const ErrorKind& kind : error_catalog()) catalog.emplace(kind.name);
  EXPECT_EQ(documented, catalog);
}

// docs/errors.md is the catalog; on a change the test writes the new text beside the build to copy.
TEST(ErrorCatalog, DocsListTheCatalog) {
  std::string expected =
      "# Error codes\n\n"
      "Generated from the error catalog (`core/errors.cpp`) by the test that checks this file\n"
      "(`tests/core/errors_test.cpp`). The service answers each as `application/problem+json` with this\n"
      "`code`, `status` and `title` and a `detail` that names what is wrong and where; a failed job's\n"
      "`error.code` is one of them too. The CLI prints the detail and exits 3 for a bad mesh.\n\n"
      "| code | HTTP status | title |\n"
      "|---|---|---|\n";
  for (const ErrorKind& kind : error_catalog()) {
    expected += "| `" + std::string(kind.name) + "` | " + std::to_string(kind.http_status) + " | " + std::string(kind.title) + " |\n";
  }
  std::ifstream in(std::filesystem::path(FLATCUT_SOURCE_DIR) / "docs/errors.md");
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (written != expected) {
    std::ofstream(std::filesystem::path(FLATCUT_BINARY_DIR) / "errors.md") << expected;
    ADD_FAILURE() << "docs/errors.md is not the catalog; the catalog's text is in " << FLATCUT_BINARY_DIR << "/errors.md";
  }
}

}  // namespace
}  // namespace flatcut
