// Every form of a job request, and what each refuses: parsed without a server.
#include "server/api/job_request.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "flatcut.pb.h"
#include "server/api/base64.h"
#include "server/api/problem.h"

namespace flatcut::api {
namespace {

const char* const triangle_pair = R"({"vertices": [[0,0,0],[1,0,0],[0,1,0],[1,1,0.5]], "faces": [[0,1,2],[1,3,2]]})";

jobs::JobInput json_input(const std::string& body) { return {"application/json", {}, body}; }

// The status and code of the ApiError that `input` raises.
std::pair<int, std::string> refusal(const jobs::JobInput& input) {
  try {
    parse_job_request(input, ReadLimits{});
  } catch (const ApiError& error) {
    return {error.status(), std::string(to_string(error.code()))};
  }
  return {0, "accepted"};
}

std::string cow_obj() {
  std::ifstream in(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(JobRequest, JsonArraysWithParameters) {
  const ParsedJob job = parse_job_request(
      json_input(std::string(R"({"mesh": )") + triangle_pair + R"(, "params": {"strategy": "curvature", "units": "cm", "max_flip_cuts": 3, "max_overlap_cuts": 0, "strict": true}})"),
      ReadLimits{});
  EXPECT_EQ(job.soup.vertex_count(), 4u);
  EXPECT_EQ(job.soup.polygon_count(), 2u);
  EXPECT_EQ(job.settings.options.strategy, CutStrategy::curvature);
  EXPECT_EQ(job.settings.options.max_flip_cuts, 3);
  EXPECT_EQ(job.settings.options.max_overlap_cuts, 0);
  EXPECT_EQ(job.settings.options.cut.intake.mode, IntakeMode::strict);
  EXPECT_EQ(job.settings.units, "cm");
}

TEST(JobRequest, EmbeddedFileAsTextAndAsBase64) {
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const ParsedJob text = parse_job_request(json_input(nlohmann::json{{"mesh", {{"format", "off"}, {"data", off}}}}.dump()), ReadLimits{});
  EXPECT_EQ(text.soup.polygon_count(), 1u);
  // "OFF\n3 1 0\n..." in base64
  const std::string encoded = "T0ZGCjMgMSAwCjAgMCAwCjEgMCAwCjAgMSAwCjMgMCAxIDIK";
  const ParsedJob decoded = parse_job_request(
      json_input(nlohmann::json{{"mesh", {{"format", "off"}, {"data", encoded}, {"encoding", "base64"}}}}.dump()), ReadLimits{});
  EXPECT_EQ(decoded.soup.positions, text.soup.positions);
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"format": "off", "data": "T0ZG*", "encoding": "base64"}})")),
            std::make_pair(400, std::string("invalid-base64")));
}

// Found by fuzz_base64: "QY==" was read as "A", as "QQ==" is, and "QUJD=" as "ABC".
TEST(JobRequest, Base64HasOneTextPerDecoding) {
  std::size_t bad = 0;
  EXPECT_EQ(decode_base64("QUJD", bad), "ABC");
  EXPECT_EQ(decode_base64("QQ==", bad), "A");
  EXPECT_EQ(decode_base64("QQ", bad), "A");
  EXPECT_EQ(decode_base64("QUI=", bad), "AB");
  EXPECT_FALSE(decode_base64("QY==", bad));  // bits past the last byte set
  EXPECT_EQ(bad, 1u);
  EXPECT_FALSE(decode_base64("QUN=", bad));
  EXPECT_FALSE(decode_base64("QQ=", bad));  // padding that does not complete the group
  EXPECT_FALSE(decode_base64("QUJD=", bad));
  EXPECT_FALSE(decode_base64("Q", bad));
}

TEST(JobRequest, RawFileWithQueryParameters) {
  const ParsedJob job = parse_job_request({"model/obj", {{"strategy", "flips"}, {"epsilon_ratio", "0.5"}}, cow_obj()}, ReadLimits{});
  EXPECT_EQ(job.soup.vertex_count(), 2903u);
  EXPECT_EQ(job.settings.options.strategy, CutStrategy::flips);
  EXPECT_DOUBLE_EQ(job.settings.options.cut.cut.epsilon_ratio, 0.5);
  const ParsedJob octets = parse_job_request({"application/octet-stream", {{"format", "obj"}}, cow_obj()}, ReadLimits{});
  EXPECT_EQ(octets.soup.polygon_count(), 5804u);
}

TEST(JobRequest, ProtobufArraysAndFile) {
  flatcut::v1::JobRequest request;
  for (double c : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) request.mutable_arrays()->add_positions(c);
  for (std::uint64_t i : {0u, 1u, 2u}) request.mutable_arrays()->add_indices(i);
  request.mutable_params()->set_units("in");
  request.mutable_params()->set_max_iterations(7);
  const ParsedJob job = parse_job_request({"application/x-protobuf", {}, request.SerializeAsString()}, ReadLimits{});
  EXPECT_EQ(job.soup.vertex_count(), 3u);
  EXPECT_EQ(job.settings.units, "in");
  EXPECT_EQ(job.settings.options.flattening.max_iterations, 7);

  request.mutable_arrays()->add_positions(1.0);  // ten numbers: not 3 per vertex
  EXPECT_EQ(refusal({"application/x-protobuf", {}, request.SerializeAsString()}), std::make_pair(422, std::string("invalid-mesh")));
  flatcut::v1::JobRequest file;
  file.mutable_file()->set_format("obj");
  file.mutable_file()->set_data(cow_obj());
  EXPECT_EQ(parse_job_request({"application/x-protobuf", {}, file.SerializeAsString()}, ReadLimits{}).soup.polygon_count(), 5804u);
  EXPECT_EQ(refusal({"application/x-protobuf", {}, "\xff\xff\xff"}), std::make_pair(400, std::string("malformed-protobuf")));
}

// A number past double's range (1e400) is refused as malformed JSON, never a 500, wherever it stands.
TEST(JobRequest, NumbersPastDoublesRangeAreMalformedJson) {
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"vertices": [[1e400,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]}})")),
            std::make_pair(400, std::string("malformed-json")));
  EXPECT_EQ(refusal(json_input(std::string(R"({"mesh": )") + triangle_pair + R"(, "params": {"epsilon": 1e400}})")),
            std::make_pair(400, std::string("malformed-json")));
  EXPECT_EQ(refusal(json_input(std::string(R"({"mesh": )") + triangle_pair + R"(, "params": {"max_flip_cuts": 1e400}})")),
            std::make_pair(400, std::string("malformed-json")));
}

// The detail says what is wrong with the body in words, not which of the JSON library's exceptions
// fired.
TEST(JobRequest, MalformedJsonDetailsCarryNoLibraryTag) {
  const auto detail = [](const std::string& body) {
    try {
      parse_job_request(json_input(body), ReadLimits{});
    } catch (const ApiError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(detail(R"({"mesh": {"vertices": [[1e400,0,0]], "faces": []}})"),
            "the body has a number out of range: number overflow parsing '1e400'");
  const std::string syntax = detail(R"({"mesh": x})");
  EXPECT_TRUE(syntax.starts_with("the body is not valid JSON: parse error at line 1, column 10")) << syntax;
  EXPECT_EQ(syntax.find("json.exception"), std::string::npos) << syntax;
}

// A malformed body is 400; a well-formed one whose mesh cannot be used is 422, whatever the form.
TEST(JobRequest, EnvelopeErrorsAreRefusedWithTheirCodes) {
  EXPECT_EQ(refusal(json_input("{\"mesh\": ")), std::make_pair(400, std::string("malformed-json")));
  EXPECT_EQ(refusal(json_input(std::string(100000, '[') + std::string(100000, ']'))), std::make_pair(400, std::string("max-depth")));
  EXPECT_EQ(refusal(json_input(std::string(R"({"mesh": )") + triangle_pair + R"(, "mesh": {}})")), std::make_pair(400, std::string("duplicate-key")));
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"vertices": [[0,0,0]], "faces": [[0,0,-1]]}})")), std::make_pair(422, std::string("invalid-mesh")));
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"vertices": [[0,0,0]], "faces": [[0,0,1.5]]}})")), std::make_pair(422, std::string("invalid-mesh")));
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"vertices": [[0,0,0]], "faces": [[0,0,18446744073709551615]]}})")),
            std::make_pair(422, std::string("invalid-mesh")));
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"vertices": [[0,0,0]], "faces": [[0,0,"3"]]}})")), std::make_pair(422, std::string("invalid-mesh")));
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"vertices": [[0,0]], "faces": []}})")), std::make_pair(422, std::string("invalid-mesh")));
  EXPECT_EQ(refusal(json_input(R"({"mesh": {"vertices": [], "faces": []}, "extra": 1})")), std::make_pair(400, std::string("unknown-field")));
}

TEST(JobRequest, ParameterErrorsNameTheParameter) {
  const auto with = [](const std::string& params) {
    return json_input(std::string(R"({"mesh": )") + triangle_pair + R"(, "params": )" + params + "}");
  };
  EXPECT_EQ(refusal(with(R"({"colour": 1})")), std::make_pair(400, std::string("unknown-parameter")));
  EXPECT_EQ(refusal(with(R"({"max_flip_cuts": "3"})")), std::make_pair(400, std::string("invalid-parameter-type")));
  EXPECT_EQ(refusal(with(R"({"max_flip_cuts": 1e12})")), std::make_pair(400, std::string("invalid-parameter-type")));
  EXPECT_EQ(refusal(with(R"({"max_flip_cuts": 100000})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal(with(R"({"max_flip_cuts": -1})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal(with(R"({"max_overlap_cuts": 2000})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal(with(R"({"max_overlap_cuts": true})")), std::make_pair(400, std::string("invalid-parameter-type")));
  EXPECT_EQ(refusal(with(R"({"epsilon_ratio": 0})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal(with(R"({"epsilon": -1})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal(with(R"({"epsilon": 0})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal(with(R"({"strategy": "best"})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal(with(R"({"units": ""})")), std::make_pair(422, std::string("invalid-parameter")));
  EXPECT_EQ(refusal({"model/obj", {{"max_iterations", "ten"}}, cow_obj()}), std::make_pair(400, std::string("invalid-parameter-type")));
  EXPECT_EQ(refusal({"model/obj", {{"epsilon_ratio", "nan"}}, cow_obj()}), std::make_pair(400, std::string("invalid-parameter-type")));
  try {
    parse_job_request(with(R"({"unfold_iterations": 1000000})"), ReadLimits{});
    ADD_FAILURE() << "accepted";
  } catch (const ApiError& error) {
    EXPECT_EQ(error.extra().at("parameter"), "unfold_iterations");
    EXPECT_NE(std::string(error.what()).find("0 to 100000"), std::string::npos) << error.what();
  }
}

TEST(JobRequest, MediaTypesAndMeshErrors) {
  EXPECT_EQ(refusal({"text/html", {}, "x"}), std::make_pair(415, std::string("unsupported-media-type")));
  EXPECT_EQ(refusal({"application/octet-stream", {}, "x"}), std::make_pair(415, std::string("format-required")));
  EXPECT_EQ(refusal({"model/obj", {}, "v 1 2\n"}), std::make_pair(422, std::string("parse-error")));
  ReadLimits small;
  small.max_faces = 10;
  try {
    parse_job_request({"model/obj", {}, cow_obj()}, small);
    ADD_FAILURE() << "accepted";
  } catch (const ApiError& error) {
    EXPECT_EQ(error.status(), 413);
    EXPECT_NE(std::string(error.what()).find("10"), std::string::npos) << error.what();
  }
}

// The request's JobParams and the result's Params carry every parameter of the table, typed as it says.
TEST(JobRequest, ProtobufMessagesCarryEveryParameter) {
  using document::job_parameters;
  using document::Parameter;
  using document::ParameterType;
  using google::protobuf::FieldDescriptor;
  const auto* request = flatcut::v1::JobParams::descriptor();
  const auto* result = flatcut::v1::Params::descriptor();
  EXPECT_EQ(static_cast<std::size_t>(request->field_count()), job_parameters().size());
  for (const Parameter& p : job_parameters()) {
    for (const auto* message : {request, result}) {
      const FieldDescriptor* field = message->FindFieldByName(std::string(p.name));
      ASSERT_NE(field, nullptr) << message->name() << " lacks " << p.name;
      const auto cpp_type = field->cpp_type();
      switch (p.type) {
        case ParameterType::string: EXPECT_EQ(cpp_type, FieldDescriptor::CPPTYPE_STRING) << p.name; break;
        case ParameterType::boolean: EXPECT_EQ(cpp_type, FieldDescriptor::CPPTYPE_BOOL) << p.name; break;
        case ParameterType::number: EXPECT_EQ(cpp_type, FieldDescriptor::CPPTYPE_DOUBLE) << p.name; break;
        case ParameterType::integer: EXPECT_EQ(cpp_type, FieldDescriptor::CPPTYPE_INT32) << p.name; break;
      }
    }
    // In the request every parameter is optional, so that an unset one keeps the table's default.
    EXPECT_TRUE(request->FindFieldByName(std::string(p.name))->has_presence()) << p.name;
  }
}

}  // namespace
}  // namespace flatcut::api
