#include "server/api/array_envelope.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "server/api/strict_json.h"

namespace flatcut::api {

namespace {

using json = nlohmann::json;

// nlohmann's SAX events, walked through the one shape accepted. Every handler returns false (which stops
// the parse) at the first event that shape does not allow: being refused here only means the strict
// parser reads the body again and says what is wrong, so doubt always refuses.
class EnvelopeReader {
 public:
  explicit EnvelopeReader(const ReadLimits& limits) : limits_(limits) {}

  bool finished() const { return place_ == Place::finished; }
  ArrayEnvelope& envelope() { return envelope_; }

  bool null() { return place_ == Place::params && param_value(json(nullptr)); }
  bool boolean(bool value) { return place_ == Place::params && param_value(json(value)); }
  bool string(json::string_t& value) { return place_ == Place::params && param_value(json(std::move(value))); }
  bool binary(json::binary_t&) { return false; }  // not in JSON text
  bool number_integer(json::number_integer_t value) {  // negative: a coordinate, never a corner
    if (place_ == Place::params) return param_value(json(value));
    return place_ == Place::vertex && coordinate(static_cast<double>(value));
  }
  bool number_unsigned(json::number_unsigned_t value) {
    if (place_ == Place::params) return param_value(json(value));
    if (place_ == Place::vertex) return coordinate(static_cast<double>(value));
    if (place_ != Place::face || value > static_cast<std::uint64_t>(INT64_MAX) || corners_ == limits_.max_face_vertices) return false;
    envelope_.soup.add_polygon_corner(static_cast<std::int64_t>(value));
    ++corners_;
    return true;
  }
  bool number_float(json::number_float_t value, const json::string_t&) {
    if (place_ == Place::params) return param_value(json(value));
    return place_ == Place::vertex && coordinate(value);
  }

  bool start_object(std::size_t) {
    switch (place_) {
      case Place::start: place_ = Place::envelope; return true;
      case Place::envelope:
        if (pending_ != Member::mesh) return false;
        place_ = Place::mesh;
        return true;
      case Place::params: return param_open(json::object());
      default: return false;
    }
  }
  bool key(json::string_t& name) {
    switch (place_) {
      case Place::envelope:
        if (name == "mesh" && first_time(seen_mesh_)) {
          pending_ = Member::mesh;
          return true;
        }
        if (name == "params" && first_time(seen_params_)) {
          place_ = Place::params;
          return true;
        }
        return false;
      case Place::mesh:
        if (name == "vertices" && first_time(seen_vertices_)) {
          pending_ = Member::vertices;
          return true;
        }
        if (name == "faces" && first_time(seen_faces_)) {
          pending_ = Member::faces;
          return true;
        }
        return false;
      case Place::params:
        if (params_.back()->contains(name)) return false;
        param_key_ = std::move(name);
        return true;
      default: return false;
    }
  }
  bool end_object() {
    switch (place_) {
      case Place::envelope:
        if (!seen_mesh_) return false;
        place_ = Place::finished;
        return true;
      case Place::mesh:
        if (!seen_vertices_ || !seen_faces_) return false;
        place_ = Place::envelope;
        pending_ = Member::none;
        return true;
      case Place::params: return param_close();
      default: return false;
    }
  }
  bool start_array(std::size_t) {
    switch (place_) {
      case Place::mesh:
        if (pending_ == Member::vertices) place_ = Place::vertices;
        else if (pending_ == Member::faces) place_ = Place::faces;
        else return false;
        pending_ = Member::none;
        return true;
      case Place::vertices: place_ = Place::vertex; coordinates_ = 0; return true;
      case Place::faces: place_ = Place::face; corners_ = 0; return true;
      case Place::params: return param_open(json::array());
      default: return false;
    }
  }
  bool end_array() {
    switch (place_) {
      case Place::vertices:
      case Place::faces: place_ = Place::mesh; return true;
      case Place::vertex:
        if (coordinates_ != 3 || envelope_.soup.positions.size() == limits_.max_vertices) return false;
        envelope_.soup.positions.push_back(vertex_);
        place_ = Place::vertices;
        return true;
      case Place::face:
        if (corners_ < 3 || envelope_.soup.polygon_count() == limits_.max_faces) return false;
        envelope_.soup.close_polygon();
        place_ = Place::faces;
        return true;
      case Place::params: return param_close();
      default: return false;
    }
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) { return false; }

 private:
  enum class Place { start, envelope, mesh, vertices, vertex, faces, face, params, finished };
  enum class Member { none, mesh, vertices, faces };  // the member whose value comes next

  static bool first_time(bool& seen) { return !std::exchange(seen, true); }
  bool coordinate(double value) {
    if (coordinates_ == 3) return false;
    vertex_[coordinates_++] = value;
    return true;
  }

  // params, whatever it holds, becomes a document as the strict parser would build it (it is small).
  json* param_slot(json value) {
    if (params_.empty()) return &envelope_.params.emplace(std::move(value));
    json& parent = *params_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(value));
      return &parent.back();
    }
    json& slot = parent[param_key_];
    slot = std::move(value);
    return &slot;
  }
  bool param_value(json value) {
    param_slot(std::move(value));
    if (params_.empty()) place_ = Place::envelope;
    return true;
  }
  bool param_open(json container) {
    // The envelope is one level; stay well inside the strict parser's depth limit.
    if (static_cast<int>(params_.size()) + 2 >= max_json_depth) return false;
    params_.push_back(param_slot(std::move(container)));
    return true;
  }
  bool param_close() {
    params_.pop_back();
    if (params_.empty()) place_ = Place::envelope;
    return true;
  }

  const ReadLimits& limits_;
  ArrayEnvelope envelope_;
  Place place_ = Place::start;
  Member pending_ = Member::none;
  bool seen_mesh_ = false, seen_params_ = false, seen_vertices_ = false, seen_faces_ = false;
  Vec3 vertex_{};
  std::size_t coordinates_ = 0;
  std::uint32_t corners_ = 0;
  std::vector<json*> params_;  // the open arrays and objects of params, innermost last
  std::string param_key_;
};

}  // namespace

std::optional<ArrayEnvelope> read_array_envelope(std::string_view body, const ReadLimits& limits) {
  EnvelopeReader reader(limits);
  if (!json::sax_parse(body.begin(), body.end(), &reader) || !reader.finished()) return std::nullopt;
  return std::move(reader.envelope());
}

}  // namespace flatcut::api
