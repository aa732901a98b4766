// The error catalog: one name, status and title per code, and the OpenAPI document listing exactly its
// names. The service can send no code outside it: ApiError, problem_response and JobError take an
// ErrorCode, not a string.
#include "core/errors.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <set>

namespace flatcut {
namespace {

TEST(ErrorCatalog, EveryCodeHasOneNameStatusAndTitle) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < error_catalog().size(); ++i) {
    const ErrorKind& kind = error_catalog()[i];
    EXPECT_EQ(static_cast<std::size_t>(kind.code), i);
    EXPECT_EQ(&kind_of(kind.code), &kind);
    EXPECT_TRUE(names.insert(kind.name).second) << kind.name;
    EXPECT_TRUE(std::regex_match(std::string(kind.name), std::regex("[a-z]+(-[a-z0-9]+)*"))) << kind.name;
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
  std::ifstream in(std::string(FLATCUT_SOURCE_DIR) + "/server/api/openapi.json");
  const nlohmann::json openapi = nlohmann::json::parse(in);
  const auto& listed = openapi.at("components").at("schemas").at("Problem").at("properties").at("code").at("enum");
  std::set<std::string> documented(listed.begin(), listed.end());
  std::set<std::string> catalog;
  for (const ErrorKind& kind : error_catalog()) catalog.emplace(kind.name);
  EXPECT_EQ(documented, catalog);
}

}  // namespace
}  // namespace flatcut
