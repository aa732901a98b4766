// The one-pass reader of the usual JSON body: the same soup as the document tree gives, and nothing
// accepted that the strict path would refuse (refusals go to that path, which names the problem).
#include "server/api/array_envelope.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/io/mesh_reader.h"
#include "server/api/job_request.h"
#include "server/api/problem.h"

namespace flatcut::api {
namespace {

std::string with_mesh(const std::string& mesh, const std::string& rest = "") { return R"({"mesh": )" + mesh + rest + "}"; }
const std::string pair_mesh = R"({"vertices": [[0,0,0],[1,0,0],[0,1,0],[1,1,0.5]], "faces": [[0,1,2],[1,3,2]]})";

TEST(ArrayEnvelope, ReadsTheCowAsTheDocumentTreeDoes) {
  std::ifstream in(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  std::ostringstream text;
  text << in.rdbuf();
  const PolygonSoup cow = read_mesh(text.str(), MeshFormat::obj);
  nlohmann::json faces = nlohmann::json::array();
  for (std::size_t f = 0; f < cow.polygon_count(); ++f) faces.push_back(std::vector<std::int64_t>(cow.polygon(f).begin(), cow.polygon(f).end()));
  // dump() writes each double with enough digits to read back exactly.
  const std::string body = nlohmann::json{{"params", {{"units", "cm"}}}, {"mesh", {{"faces", faces}, {"vertices", cow.positions}}}}.dump();

  const auto read = read_array_envelope(body, ReadLimits{});
  ASSERT_TRUE(read);
  EXPECT_EQ(read->soup.positions, cow.positions);
  EXPECT_EQ(read->soup.polygon_offsets, cow.polygon_offsets);
  EXPECT_EQ(read->soup.polygon_vertices, cow.polygon_vertices);
  EXPECT_EQ(read->soup.format, MeshFormat::arrays);
  ASSERT_TRUE(read->params);
  EXPECT_EQ(*read->params, (nlohmann::json{{"units", "cm"}}));
}

TEST(ArrayEnvelope, NumbersOfEveryJsonKind) {
  const auto read = read_array_envelope(
      with_mesh(R"({"faces": [[0, 1, 2, 9223372036854775807]], "vertices": [[-3, 18446744073709551615, 1.5e-3], [0.1, -0, 2E2], [1,2,3]]})"),
      ReadLimits{});
  ASSERT_TRUE(read);
  EXPECT_EQ(read->soup.positions, (std::vector<Vec3>{{-3.0, 18446744073709551615.0, 1.5e-3}, {0.1, -0.0, 200.0}, {1, 2, 3}}));
  EXPECT_EQ(read->soup.polygon_vertices, (std::vector<std::int64_t>{0, 1, 2, INT64_MAX}));
  EXPECT_FALSE(read->params);
}

TEST(ArrayEnvelope, ParamsOfAnyShapeAreKeptForTheirChecks) {
  for (const std::string params : {R"({"max_flip_cuts": 3, "strict": true, "epsilon": -0.5, "x": [1, {"y": null}]})", "null", "5", "[]"}) {
    const auto read = read_array_envelope(with_mesh(pair_mesh, R"(, "params": )" + params), ReadLimits{});
    ASSERT_TRUE(read) << params;
    ASSERT_TRUE(read->params) << params;
    EXPECT_EQ(*read->params, nlohmann::json::parse(params)) << params;
  }
}

TEST(ArrayEnvelope, LeavesEverythingElseToTheStrictParser) {
  const ReadLimits limits;
  const std::vector<std::string> others = {
      "", "{", "[]", "5", R"({"mesh": )" + pair_mesh + "} x", with_mesh(pair_mesh, ", "),
      R"({"params": {}})",                                                        // no mesh
      with_mesh(pair_mesh, R"(, "mesh": {})"),                                    // mesh twice
      with_mesh(pair_mesh, R"(, "params": {}, "params": {})"),                    // params twice
      with_mesh(pair_mesh, R"(, "params": {"units": "mm", "units": "cm"})"),      // a parameter twice
      with_mesh(pair_mesh, R"(, "extra": 1)"),                                    // unknown member
      with_mesh(R"({"format": "off", "data": "OFF"})"),                           // an embedded file
      with_mesh(R"({"vertices": [[0,0,0]], "faces": [], "encoding": "text"})"),   // unknown mesh member
      with_mesh(R"({"vertices": [[0,0,0]], "vertices": [], "faces": []})"),
      with_mesh(R"({"vertices": [[0,0,0]]})"), with_mesh(R"({"faces": []})"), with_mesh("[]"), with_mesh("null"),
      with_mesh(R"({"vertices": {}, "faces": []})"), with_mesh(R"({"vertices": [], "faces": 3})"),
      with_mesh(R"({"vertices": [[0,0]], "faces": []})"), with_mesh(R"({"vertices": [[0,0,0,0]], "faces": []})"),
      with_mesh(R"({"vertices": [[0,0,"0"]], "faces": []})"), with_mesh(R"({"vertices": [[0,0,[0]]], "faces": []})"),
      with_mesh(R"({"vertices": [0], "faces": []})"), with_mesh(R"({"vertices": [[0,0,null]], "faces": []})"),
      with_mesh(R"({"vertices": [], "faces": [[0,1]]})"), with_mesh(R"({"vertices": [], "faces": [[0,1,-1]]})"),
      with_mesh(R"({"vertices": [], "faces": [[0,1,1.0]]})"), with_mesh(R"({"vertices": [], "faces": [[0,1,"2"]]})"),
      with_mesh(R"({"vertices": [], "faces": [[0,1,9223372036854775808]]})"), with_mesh(R"({"vertices": [], "faces": [7]})"),
      with_mesh(pair_mesh, R"(, "params": )" + std::string(80, '[') + std::string(80, ']')),  // deeper than allowed
  };
  for (const std::string& body : others) EXPECT_FALSE(read_array_envelope(body, limits)) << body;
}

TEST(ArrayEnvelope, LimitsAreLeftToTheStrictPathWhichStatesThem) {
  ReadLimits limits;
  limits.max_vertices = 3;
  EXPECT_FALSE(read_array_envelope(with_mesh(pair_mesh), limits));
  limits = ReadLimits{};
  limits.max_faces = 1;
  EXPECT_FALSE(read_array_envelope(with_mesh(pair_mesh), limits));
  limits = ReadLimits{};
  limits.max_face_vertices = 3;
  EXPECT_TRUE(read_array_envelope(with_mesh(pair_mesh), limits));
  EXPECT_FALSE(read_array_envelope(with_mesh(R"({"vertices": [], "faces": [[0,1,2,3]]})"), limits));
  try {
    parse_job_request({"application/json", {}, with_mesh(R"({"vertices": [], "faces": [[0,1,2,3]]})")}, limits);
    ADD_FAILURE() << "accepted";
  } catch (const ApiError& error) {
    EXPECT_EQ(error.status(), 413);
    EXPECT_EQ(error.code(), ErrorCode::mesh_too_large);
    EXPECT_NE(std::string(error.what()).find("mesh.faces[0] has 4 corners in one face, over the limit of 3"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace flatcut::api
