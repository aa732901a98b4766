// The protobuf result, filled from the JSON document by its descriptor, is the message protobuf's own
// JSON mapping reads from that document's text.
#include "server/proto/result_proto.h"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "core/io/mesh_reader.h"
#include "core/pipeline/flatten_pipeline.h"
#include "flatcut.pb.h"
#include "document/result_json.h"

namespace flatcut::proto {
namespace {

// The schema writes vertex pairs and triples as flat repeated numbers: [[a, b], [c, d]] -> [a, b, c, d].
nlohmann::json rows_flattened(const nlohmann::json& value) {
  if (value.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, member] : value.items()) out[key] = rows_flattened(member);
    return out;
  }
  if (!value.is_array()) return value;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& element : value) {
    if (element.is_array()) {
      for (const auto& number : element) out.push_back(number);
    } else {
      out.push_back(rows_flattened(element));
    }
  }
  return out;
}

flatcut::v1::Result through_json_text(const nlohmann::json& document) {
  flatcut::v1::Result result;
  const auto status = google::protobuf::util::JsonStringToMessage(rows_flattened(document).dump(), &result);
  EXPECT_TRUE(status.ok()) << status.message();
  return result;
}

nlohmann::json result_document(const std::string& file, const std::string& units) {
  document::JobSettings settings;
  settings.options.flattening.max_iterations = 30;  // the documents' shape matters here, not their quality
  settings.units = units;
  const FlattenJobResult result = run_flatten_job(read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/" + file), settings.options);
  return flatten_result_json(result, settings);
}

void expect_same_message(const nlohmann::json& document) {
  flatcut::v1::Result direct;
  ASSERT_TRUE(direct.ParseFromString(encode_result(document)));
  ASSERT_EQ(static_cast<std::size_t>(direct.pattern().faces_size()), 3 * document["pattern"]["faces"].size());
  google::protobuf::util::MessageDifferencer differencer;
  std::string differences;
  differencer.ReportDifferencesToString(&differences);
  EXPECT_TRUE(differencer.Compare(through_json_text(document), direct)) << differences;
}

TEST(ResultProto, TheCowAsProtobufsJsonMappingReadsIt) {
  const nlohmann::json document = result_document("cow.obj", "mm");
  ASSERT_FALSE(document["input"]["repairs"].empty());  // the pinched vertex: repairs with their edges
  expect_same_message(document);
}

TEST(ResultProto, TheTeapotsPiecesAndRepairsAsProtobufsJsonMappingReadsThem) {
  const nlohmann::json document = result_document("teapot.obj", "in");
  ASSERT_GT(document["pattern"]["pieces"].size(), 1u);
  ASSERT_FALSE(document["input"]["repairs"].empty());
  expect_same_message(document);
}

TEST(ResultProto, AMemberTheSchemaLacksOrOfAnotherTypeIsNamed) {
  const auto refusal = [](const nlohmann::json& document) {
    try {
      encode_result(document);
    } catch (const std::runtime_error& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal({{"pattern", {{"colour", 1}}}}).find("pattern.colour is not a field of flatcut.v1.Pattern"), std::string::npos);
  EXPECT_NE(refusal({{"metrics", {{"area_distortion", "low"}}}}).find("metrics.area_distortion is not a finite number"), std::string::npos);
  EXPECT_NE(refusal({{"pattern", {{"faces", {-1}}}}}).find("pattern.faces is not a whole number"), std::string::npos);
  EXPECT_NE(refusal({{"seams", 3}}).find("seams is not an object"), std::string::npos);
  EXPECT_EQ(refusal({{"metrics", {{"area_distortion", nullptr}}}}), "accepted");  // null: unset, as in the JSON mapping
}

}  // namespace
}  // namespace flatcut::proto
