// The job parameters: the one table of every setting a user can give a cut or flatten job, with its
// type, default, range and help. The CLI's flags and --help, the service's JSON, query and protobuf
// validation, and the result document read it; tests check openapi.json, flatcut.proto and
// flatcut.d.ts against it. Defaults are not written here: each is read from the core's options structs,
// default-constructed, so the two cannot disagree.
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/errors.h"
#include "core/export/marker_nesting.h"
#include "core/export/pattern_print.h"
#include "core/pipeline/flatten_pipeline.h"

namespace flatcut::document {

// A job's settings as the parameters set them.
struct JobSettings {
  FlattenJobOptions options;
  std::string units = "mm";  // the unit of the mesh's coordinates, carried into the outputs
  std::optional<double> seam_allowance;  // in `units`; unset: seam_allowance() below
  std::optional<double> hem_allowance;   // of the surface's own boundary, in `units`; unset: seam_allowance()
  std::optional<std::string> seam_allowances;  // "SEAM:WIDTH,...": seams with an allowance of their own
  std::optional<std::string> seams;  // the given seams as written; parsed into options.cut.given_seams
  std::optional<std::string> forbidden;  // the forbidden region as written; parsed into options.cut.forbidden
  std::optional<std::string> grain;      // the grain directions as written; parsed into options.grain
  std::optional<std::string> symmetry;   // the mirror plane as written; parsed into options.cut.symmetry
  std::optional<std::string> seams_result;  // with seams_from result: the earlier result's job id or file
  std::optional<double> max_strain_warp;  // a woven fabric's bounds (flatten_options() makes options.fabric)
  std::optional<double> max_strain_weft;
  std::optional<double> notch_spacing;   // in `units`; unset: notch_spacing() below
  Paper paper = Paper::a4;               // the PDF's
  double print_scale = 1.0;
  double nest_width = 0.0;               // the marker's strip width in `units`; 0: no marker
  std::optional<double> nest_gap;        // in `units`; unset: nest_options() below
  std::string nest_rotations = "0,180";  // the turns the nesting may give a piece, in degrees
};

// The cut line's distance outside the sew line, in the settings' units: as set, or else 10 mm in those
// units (10 mm, 1 cm, 0.01 m, 0.394 in), or none in units it cannot convert.
double seam_allowance(const JobSettings& settings);
// The seams with an allowance of their own, by their index in the result's seams.paths.
std::map<std::size_t, double> seam_allowance_overrides(const JobSettings& settings);
// "3:15,7:0" as {3: 15, 7: 0}: seam indices from 0 to 1e6, widths from 0 to 1e6, each seam once;
// nullopt for text not of that form.
std::optional<std::map<std::size_t, double>> parse_seam_allowances(std::string_view text);
// "0,5,9;1:2:3,4:5:6" as its paths: ;-separated, each two or more ,-separated points, a point a vertex
// id or x:y:z (finite numbers); nullopt for text not of that form.
std::optional<std::vector<GivenSeam>> parse_given_seams(std::string_view text);
// The seams as a JSON array of paths, each an array of vertex ids or [x, y, z] points, in the text form
// parse_given_seams() reads; nullopt for JSON not of that shape.
std::optional<std::string> given_seams_text(const nlohmann::json& paths);
// "faces:0-99,120;vertices:5;ball:0,0,10,2.5" as its region: ;-separated items, each faces: or
// vertices: with ,-separated ids or inclusive ranges a-b (a <= b), or ball: with x, y, z and a radius
// over 0 (finite numbers); nullopt for text not of that form.
std::optional<ForbiddenRegion> parse_forbidden_region(std::string_view text);
// "0,1,0;120:1,0,0" as its grain directions: ;-separated items, each x,y,z (finite, not all 0),
// optionally after an input face id and a colon; nullopt for text not of that form.
std::optional<std::vector<GivenGrain>> parse_grain(std::string_view text);
// "1,0,0" or "1,0,0,2.5" as the plane normal . x = offset (offset 0 when left out): finite numbers,
// the normal not all 0; nullopt for text not of that form.
std::optional<SymmetryPlane> parse_symmetry_plane(std::string_view text);
// The pattern files' view of a job's pattern, with the settings' units, allowances and notch spacing.
PatternView pattern_view(const JobSettings& settings, const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened,
                         std::span<const Vec3> positions, std::span<const Vec2> uv, const PatternMetrics& metrics,
                         const std::string& job);
PatternView pattern_view(const JobSettings& settings, const FlattenJobResult& result, const std::string& job);
// The distance between a seam's notches, in the settings' units: as set, or else 100 mm in those
// units, or 0 (notches at the seams' ends only) in units it cannot convert.
double notch_spacing(const JobSettings& settings);
// The PDF's paper (as set, or A4) and scale.
PrintOptions print_options(const JobSettings& settings);
// The marker's nesting: the strip width, the gap (as set, or else 5 mm in the units, or none in
// units it cannot convert) and the turns.
NestOptions nest_options(const JobSettings& settings);
// The flatten job's options for these settings: their options, the layout leaving room between the
// pieces for their cut lines, with seams_from result no cut of flatcut's own, and with a fabric bound
// its fabric (an unset one of the two max_strain).
FlattenJobOptions flatten_options(const JobSettings& settings);
// The seams and triangles of an earlier result document (seams_from result): its seams.paths, and its
// pattern's faces by input vertex ids. Throws Error(invalid_parameter) naming what is missing or
// malformed.
EarlierSeams earlier_seams(const nlohmann::json& result);

enum class ParameterType { string, integer, number, boolean };

// Which jobs read a parameter: every command that reads a mesh, the cut and flatten jobs, or only flatten.
enum class ParameterScope { intake, cut, flatten };

struct Parameter {
  std::string_view name;  // as in JSON, the query, protobuf and the result: "max_flip_cuts"
  ParameterType type;
  ParameterScope scope;
  std::string_view help;    // one sentence for --help, the OpenAPI description and the docs
  std::string_view unit{};  // of a number ("1/length^2"), empty where it has none
  // Numbers and integers: the range, both ends included unless exclusive_minimum.
  std::optional<double> minimum{}, maximum{};
  bool exclusive_minimum = false;
  // Strings: the choices (empty: any 1 to max_length printable ASCII characters but the space, of
  // `form` when it is set).
  std::span<const std::string_view> choices{};
  std::size_t max_length = 0;
  std::string_view form{};                       // the form in words, for the docs and errors
  bool (*has_form)(std::string_view text) = nullptr;
  // The value in `settings` (null where unset); the default is this of JobSettings{}.
  nlohmann::json (*read)(const JobSettings& settings);
  // Stores a value already checked against the type and range.
  void (*write)(JobSettings& settings, const nlohmann::json& value);
};

// The table, in the order --help and the docs list it.
std::span<const Parameter> job_parameters();
const Parameter* find_parameter(std::string_view name);
nlohmann::json default_value(const Parameter& parameter);
// "--max-flip-cuts"; a boolean also has "--no-" + the rest.
std::string flag_of(const Parameter& parameter);
// The range or choices in words: "a whole number from 0 to 1024", "curvature, flips or auto".
std::string allowed_values(const Parameter& parameter);

// A parameter's value that is the wrong type or out of range; names the parameter.
class ParameterError : public Error {
 public:
  ParameterError(ErrorCode code, std::string parameter, const std::string& message)
      : Error(code, message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

// Checks `value` against the parameter and stores it. Throws ParameterError: invalid_parameter_type
// for the wrong JSON type, invalid_parameter for a value outside the range or choices.
void apply_parameter(JobSettings& settings, const Parameter& parameter, const nlohmann::json& value);
// Every member of a params object; an unknown name is unknown_parameter, a non-object invalid_envelope.
void apply_parameters(JobSettings& settings, const nlohmann::json& params);
// Text (a query value, a command-line argument) typed as the parameter wants it, for apply_parameter:
// "12" for an integer, "true"/"false"/"1"/"0" for a boolean. Throws invalid_parameter_type.
nlohmann::json parse_parameter_text(const Parameter& parameter, std::string_view text);

}  // namespace flatcut::document
