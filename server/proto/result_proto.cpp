#include "server/proto/result_proto.h"

#include <google/protobuf/util/json_util.h>

#include <stdexcept>

#include "flatcut.pb.h"

namespace flatcut::proto {

namespace {

// [[a, b], [c, d]] -> [a, b, c, d]
nlohmann::json flattened(const nlohmann::json& nested) {
  nlohmann::json flat = nlohmann::json::array();
  for (const auto& row : nested) {
    for (const auto& value : row) flat.push_back(value);
  }
  return flat;
}

void flatten_edges(nlohmann::json& findings) {
  for (auto& finding : findings) {
    if (finding.contains("edges")) finding["edges"] = flattened(finding["edges"]);
  }
}

}  // namespace

std::string encode_result(const nlohmann::json& document) {
  nlohmann::json copy = document;
  copy["pattern"]["faces"] = flattened(copy["pattern"]["faces"]);
  copy["pattern"]["vertices"] = flattened(copy["pattern"]["vertices"]);
  copy["seams"]["edges"] = flattened(copy["seams"]["edges"]);
  flatten_edges(copy["input"]["defects"]);
  flatten_edges(copy["input"]["repairs"]);
  flatcut::v1::Result result;
  const auto status = google::protobuf::util::JsonStringToMessage(copy.dump(), &result);
  if (!status.ok()) throw std::runtime_error("the result document does not fit flatcut.v1.Result: " + std::string(status.message()));
  return result.SerializeAsString();
}

}  // namespace flatcut::proto
