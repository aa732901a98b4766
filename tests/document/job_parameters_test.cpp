// The job parameter table: its checks, and the other places that list the parameters (the OpenAPI
// document, the JS client's types) held to it; job_request_test holds the protobuf messages to it.
#include "document/job_parameters.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "expect_error.h"

namespace flatcut::document {
namespace {

using nlohmann::json;

std::string source_file(const std::string& path) {
  std::ifstream in(std::string(FLATCUT_SOURCE_DIR) + "/" + path);
  EXPECT_TRUE(in) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string type_name(ParameterType type) {
  switch (type) {
    case ParameterType::string:
      return "string";
    case ParameterType::integer:
      return "integer";
    case ParameterType::number:
      return "number";
    case ParameterType::boolean:
      return "boolean";
  }
  return {};
}

// The OpenAPI schema of a parameter, as the table defines it.
json openapi_schema(const Parameter& p) {
  json schema = {{"type", type_name(p.type)}};
  if (!p.choices.empty()) schema["enum"] = std::vector<std::string>(p.choices.begin(), p.choices.end());
  if (p.max_length > 0) {
    schema["minLength"] = 1;
    schema["maxLength"] = p.max_length;
    schema["pattern"] = "^[!-~]+$";
  }
  if (p.minimum)
    schema["minimum"] = p.type == ParameterType::integer ? json(static_cast<int>(*p.minimum)) : json(*p.minimum);
  if (p.maximum)
    schema["maximum"] = p.type == ParameterType::integer ? json(static_cast<int>(*p.maximum)) : json(*p.maximum);
  if (p.exclusive_minimum) schema["exclusiveMinimum"] = true;
  const json fallback = default_value(p);
  if (!fallback.is_null()) schema["default"] = fallback;
  std::string description(p.help);
  if (!p.unit.empty()) description += " Unit: " + std::string(p.unit) + ".";
  schema["description"] = description;
  return schema;
}

// Given seams: ;-separated paths of ,-separated points, each a vertex id or x:y:z; two points or more.
TEST(JobParameters, GivenSeamsArePathsOfIdsOrPoints) {
  const auto seams = parse_given_seams("0,5,9;1.5:-2:3e1,7");
  ASSERT_TRUE(seams);
  ASSERT_EQ(seams->size(), 2u);
  EXPECT_EQ((*seams)[0].size(), 3u);
  EXPECT_EQ((*seams)[0][2].vertex, 9u);
  EXPECT_FALSE((*seams)[1][0].vertex);
  EXPECT_EQ((*seams)[1][0].point, (Vec3{1.5, -2.0, 30.0}));
  EXPECT_EQ((*seams)[1][1].vertex, 7u);
  for (const char* bad : {"", "0", "0,", ",0", "0,1;", ";0,1", "0,1;2", "0,-1", "0,x", "0,1:2", "0,1:2:3:4", "0,1:2:nan",
                          "0,1:2:inf", "0,1:2:", "0;1", "0 1", "0,,1"}) {
    EXPECT_EQ(parse_given_seams(bad), std::nullopt) << bad;
  }
  JobSettings settings;
  apply_parameter(settings, *find_parameter("seams"), "4,5,6");
  EXPECT_EQ(flatten_options(settings).cut.given_seams.size(), 1u);
  EXPECT_EQ(find_parameter("seams")->read(settings), "4,5,6");
  try {
    apply_parameter(settings, *find_parameter("seams"), "4");
    FAIL() << "a path of one point was taken";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.parameter(), "seams");
    EXPECT_EQ(error.code(), ErrorCode::invalid_parameter);
  }
}

// The forbidden region: ;-separated items, faces: and vertices: with ids or ranges, ball: with a centre
// and a radius over 0; anything else is refused naming the parameter.
TEST(JobParameters, ForbiddenRegionsAreFacesVerticesOrBalls) {
  const auto region = parse_forbidden_region("faces:0-99,120;vertices:5;ball:0,-1.5,1e1,2.5;faces:7");
  ASSERT_TRUE(region);
  ASSERT_EQ(region->faces.size(), 3u);
  EXPECT_EQ(region->faces[0].first, 0u);
  EXPECT_EQ(region->faces[0].last, 99u);
  EXPECT_EQ(region->faces[1].first, 120u);
  EXPECT_EQ(region->faces[1].last, 120u);
  EXPECT_EQ(region->faces[2].first, 7u);
  ASSERT_EQ(region->vertices.size(), 1u);
  EXPECT_EQ(region->vertices[0].last, 5u);
  ASSERT_EQ(region->balls.size(), 1u);
  EXPECT_EQ(region->balls[0].centre, (Vec3{0.0, -1.5, 10.0}));
  EXPECT_EQ(region->balls[0].radius, 2.5);
  for (const char* bad : {"", "faces", "faces:", "faces:1,", "faces:-1", "faces:5-2", "faces:1-", "faces:x", "edges:1", "faces:1;",
                          ";faces:1", "ball:0,0,0", "ball:0,0,0,0", "ball:0,0,0,-1", "ball:0,0,nan,1", "ball:0,0,0,1,2",
                          "vertices:1 2", "faces:1;;vertices:2"}) {
    EXPECT_FALSE(parse_forbidden_region(bad).has_value()) << bad;
  }
  JobSettings settings;
  apply_parameter(settings, *find_parameter("forbidden"), "vertices:4-6");
  EXPECT_EQ(flatten_options(settings).cut.forbidden.vertices.size(), 1u);
  EXPECT_EQ(find_parameter("forbidden")->read(settings), "vertices:4-6");
  try {
    apply_parameter(settings, *find_parameter("forbidden"), "faces:3-1");
    FAIL() << "a backward range was taken";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.parameter(), "forbidden");
    EXPECT_EQ(error.code(), ErrorCode::invalid_parameter);
  }
}

// The mirror plane: nx,ny,nz through the origin, or nx,ny,nz,offset.
TEST(JobParameters, SymmetryIsANormalAndAnOffset) {
  const auto through_origin = parse_symmetry_plane("1,0,0");
  ASSERT_TRUE(through_origin);
  EXPECT_EQ(through_origin->normal, (Vec3{1.0, 0.0, 0.0}));
  EXPECT_EQ(through_origin->offset, 0.0);
  const auto offset = parse_symmetry_plane("0,2,0,-1.5e1");
  ASSERT_TRUE(offset);
  EXPECT_EQ(offset->normal, (Vec3{0.0, 2.0, 0.0}));
  EXPECT_EQ(offset->offset, -15.0);
  for (const char* bad : {"", "1,0", "1,0,0,0,0", "0,0,0", "0,0,0,1", "1,0,nan", "1,0,0,inf", "1,0,0,", ",1,0,0", "1 0 0", "x,0,0"}) {
    EXPECT_FALSE(parse_symmetry_plane(bad).has_value()) << bad;
  }
  JobSettings settings;
  apply_parameter(settings, *find_parameter("symmetry"), "0,0,1,2");
  ASSERT_TRUE(flatten_options(settings).cut.symmetry);
  EXPECT_EQ(flatten_options(settings).cut.symmetry->offset, 2.0);
}

// Grain directions: ;-separated x,y,z, each for all pieces or, after FACE:, for the piece of that face.
TEST(JobParameters, GrainIsDirectionsForAllOrByFace) {
  const auto grain = parse_grain("0,1,0;120:1,0,-2.5e-1");
  ASSERT_TRUE(grain);
  ASSERT_EQ(grain->size(), 2u);
  EXPECT_FALSE((*grain)[0].face);
  EXPECT_EQ((*grain)[0].direction, (Vec3{0.0, 1.0, 0.0}));
  EXPECT_EQ((*grain)[1].face, 120u);
  EXPECT_EQ((*grain)[1].direction, (Vec3{1.0, 0.0, -0.25}));
  for (const char* bad : {"", "0,1", "0,1,0,1", "0,0,0", "a:0,1,0", "-1:0,1,0", "0,1,0;", ";0,1,0", "0,nan,0", "0,inf,0", "1:2:0,1,0",
                          "0 1 0"}) {
    EXPECT_FALSE(parse_grain(bad).has_value()) << bad;
  }
  JobSettings settings;
  apply_parameter(settings, *find_parameter("grain"), "3:0,0,1");
  EXPECT_EQ(flatten_options(settings).grain.size(), 1u);
  EXPECT_EQ(find_parameter("grain")->read(settings), "3:0,0,1");
}

// The seams' JSON array form as their text form, and what is not one.
TEST(JobParameters, GivenSeamsJsonArraysReadAsTheirText) {
  EXPECT_EQ(given_seams_text(json::parse("[[0, 5, 9], [[1.5, -2, 30], 7]]")), "0,5,9;1.5:-2:30,7");
  for (const char* bad : {"[]", "{}", "[1, 2]", "[[0, -1]]", "[[[1, 2]]]", "[[\"a\"]]", "[[[1, 2, \"z\"]]]"}) {
    EXPECT_EQ(given_seams_text(json::parse(bad)), std::nullopt) << bad;
  }
}

// An earlier result document's seams and triangles (seams_from result), and what is not one.
TEST(JobParameters, AnEarlierResultGivesItsSeamsAndTriangles) {
  const json result = json::parse(R"({"seams": {"paths": [{"vertices": [4, 5, 6], "reason": "strain"}]},
                                      "pattern": {"faces": [[0, 1, 2], [2, 1, 3]], "source_vertex": [4, 5, 6, 5]}})");
  const EarlierSeams earlier = earlier_seams(result);
  ASSERT_EQ(earlier.paths.size(), 1u);
  EXPECT_EQ(earlier.paths[0].size(), 3u);
  EXPECT_EQ(earlier.paths[0][2].vertex, 6u);
  EXPECT_EQ(earlier.triangles, (std::vector<std::array<std::uint64_t, 3>>{{4, 5, 6}, {6, 5, 5}}));
  for (const char* bad : {R"([])", R"({"seams": {}})", R"({"seams": {"paths": 3}, "pattern": {}})",
                          R"({"seams": {"paths": [{"vertices": [1]}]}, "pattern": {"faces": [], "source_vertex": []}})",
                          R"({"seams": {"paths": []}, "pattern": {"faces": [[0, 1]], "source_vertex": [0, 1]}})",
                          R"({"seams": {"paths": []}, "pattern": {"faces": [[0, 1, 9]], "source_vertex": [0, 1]}})",
                          R"({"seams": {"paths": [{"vertices": [-1, 2]}]}, "pattern": {"faces": [], "source_vertex": []}})"}) {
    testing::expect_error([&] { (void)earlier_seams(json::parse(bad)); }, "invalid-parameter",
                          "seams_result: the earlier result is not a flatcut result document");
  }
}

// Seams with allowances of their own: SEAM:WIDTH pairs, each seam once; anything else is refused
// naming the parameter and the form.
TEST(JobParameters, SeamAllowancesAreSeamWidthPairs) {
  EXPECT_EQ(parse_seam_allowances("3:15,7:0"), (std::map<std::size_t, double>{{3, 15.0}, {7, 0.0}}));
  EXPECT_EQ(parse_seam_allowances("0:2.5"), (std::map<std::size_t, double>{{0, 2.5}}));
  for (const char* bad : {"", "3", "3:", ":1", "a:1", "3:x", "3:-1", "3:1e7", "3:15,", ",3:15", "3:15,3:1", "3:15;7:0", "-1:2",
                          "1000001:1", "3:nan", "3: 1"}) {
    EXPECT_EQ(parse_seam_allowances(bad), std::nullopt) << bad;
  }
  JobSettings settings;
  apply_parameter(settings, *find_parameter("seam_allowances"), "2:30");
  EXPECT_EQ(seam_allowance_overrides(settings), (std::map<std::size_t, double>{{2, 30.0}}));
  EXPECT_EQ(flatten_options(settings).layout.min_gap, 4 * 30.0);  // room for the widest cut line
  try {
    apply_parameter(settings, *find_parameter("seam_allowances"), "2=30");
    FAIL() << "2=30 was taken";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.parameter(), "seam_allowances");
    EXPECT_EQ(error.code(), ErrorCode::invalid_parameter);
    EXPECT_NE(std::string(error.what()).find("SEAM:WIDTH pairs"), std::string::npos) << error.what();
  }
}

TEST(JobParameters, NamesAreUniqueAndFlagsFollowThem) {
  std::set<std::string_view> names;
  for (const Parameter& p : job_parameters()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_EQ(find_parameter(p.name), &p);
    EXPECT_FALSE(p.help.empty()) << p.name;
  }
  EXPECT_EQ(flag_of(*find_parameter("max_flip_cuts")), "--max-flip-cuts");
  EXPECT_EQ(find_parameter("colour"), nullptr);
}

// Unset, the seam allowance is 10 mm in the result's units; the layout then leaves room for two cut
// lines of a mitre's reach (twice the allowance) between the pieces.
TEST(JobParameters, TheSeamAllowanceIsTenMillimetresInTheUnitsUnlessSet) {
  for (const auto& [units, allowance] : {std::pair{"mm", 10.0}, {"cm", 1.0}, {"m", 0.01}, {"in", 10.0 / 25.4}, {"furlong", 0.0}}) {
    JobSettings settings;
    apply_parameter(settings, *find_parameter("units"), units);
    EXPECT_DOUBLE_EQ(seam_allowance(settings), allowance) << units;
    EXPECT_DOUBLE_EQ(flatten_options(settings).layout.min_gap, 4 * allowance) << units;
    EXPECT_EQ(find_parameter("seam_allowance")->read(settings), allowance) << units;
  }
  JobSettings none;
  apply_parameter(none, *find_parameter("seam_allowance"), 0.0);
  apply_parameter(none, *find_parameter("units"), "cm");
  EXPECT_EQ(seam_allowance(none), 0.0);
  EXPECT_EQ(flatten_options(none).layout.min_gap, 0.0);
  EXPECT_EQ(default_value(*find_parameter("seam_allowance")), 10.0);
}

// Unset, notches are 100 mm apart in the result's units; at the seams' ends only in units that do not convert.
TEST(JobParameters, NotchesAreAHundredMillimetresApartInTheUnitsUnlessSet) {
  for (const auto& [units, spacing] : {std::pair{"mm", 100.0}, {"cm", 10.0}, {"m", 0.1}, {"in", 100.0 / 25.4}, {"furlong", 0.0}}) {
    JobSettings settings;
    apply_parameter(settings, *find_parameter("units"), units);
    EXPECT_DOUBLE_EQ(notch_spacing(settings), spacing) << units;
  }
  JobSettings set;
  apply_parameter(set, *find_parameter("notch_spacing"), 25.0);
  EXPECT_EQ(notch_spacing(set), 25.0);
}

TEST(JobParameters, DefaultsAreTheCoreOptionsDefaults) {
  const FlattenJobOptions core;
  EXPECT_EQ(default_value(*find_parameter("max_flip_cuts")), core.max_flip_cuts);
  EXPECT_EQ(default_value(*find_parameter("strategy")), "strain");
  EXPECT_EQ(default_value(*find_parameter("max_strain")), core.max_strain);
  EXPECT_EQ(default_value(*find_parameter("strain_quantile")), core.strain_quantile);
  EXPECT_EQ(default_value(*find_parameter("max_cuts")), core.max_cuts);
  EXPECT_EQ(default_value(*find_parameter("epsilon_ratio")), core.cut.cut.epsilon_ratio);
  EXPECT_TRUE(default_value(*find_parameter("epsilon")).is_null());
  EXPECT_EQ(default_value(*find_parameter("unfold_iterations")), core.flattening.unfold_iterations);
  EXPECT_EQ(default_value(*find_parameter("units")), "mm");
  // Every parameter reads back what it stored, its default included.
  for (const Parameter& p : job_parameters()) {
    JobSettings settings;
    const json fallback = default_value(p);
    if (fallback.is_null()) continue;
    apply_parameter(settings, p, fallback);
    EXPECT_EQ(p.read(settings), fallback) << p.name;
  }
}

TEST(JobParameters, ValuesAreCheckedAgainstTypeAndRange) {
  JobSettings settings;
  const auto code_of = [&](std::string_view name, const json& value) {
    try {
      apply_parameter(settings, *find_parameter(name), value);
    } catch (const ParameterError& error) {
      EXPECT_EQ(error.parameter(), name);
      return std::string(to_string(error.code()));
    }
    return std::string("accepted");
  };
  EXPECT_EQ(code_of("max_flip_cuts", 1024), "accepted");
  EXPECT_EQ(settings.options.max_flip_cuts, 1024);
  EXPECT_EQ(code_of("max_flip_cuts", 1025), "invalid-parameter");
  EXPECT_EQ(code_of("max_flip_cuts", -1), "invalid-parameter");
  EXPECT_EQ(code_of("max_flip_cuts", 18446744073709551615ull), "invalid-parameter");
  EXPECT_EQ(code_of("max_flip_cuts", 2.5), "invalid-parameter-type");
  EXPECT_EQ(code_of("max_flip_cuts", "3"), "invalid-parameter-type");
  EXPECT_EQ(code_of("epsilon_ratio", 1.0), "accepted");
  EXPECT_EQ(code_of("epsilon_ratio", 0.0), "invalid-parameter");  // the minimum is exclusive
  EXPECT_EQ(code_of("epsilon_ratio", 1.0000001), "invalid-parameter");
  EXPECT_EQ(code_of("epsilon", 1e-9), "accepted");
  EXPECT_EQ(code_of("epsilon", -1.0), "invalid-parameter");
  EXPECT_EQ(code_of("strategy", "flips"), "accepted");
  EXPECT_EQ(settings.options.strategy, CutStrategy::flips);
  EXPECT_EQ(code_of("strategy", "best"), "invalid-parameter");
  EXPECT_EQ(code_of("units", "cm"), "accepted");
  EXPECT_EQ(code_of("units", ""), "invalid-parameter");
  EXPECT_EQ(code_of("units", "m m"), "invalid-parameter");
  EXPECT_EQ(code_of("units", std::string(17, 'x')), "invalid-parameter");
  EXPECT_EQ(code_of("strict", 1), "invalid-parameter-type");
  EXPECT_THROW(apply_parameters(settings, json::array()), Error);
  EXPECT_THROW(apply_parameters(settings, {{"colour", 1}}), ParameterError);
}

TEST(JobParameters, TextIsTypedAsTheParameterWantsIt) {
  EXPECT_EQ(parse_parameter_text(*find_parameter("max_flip_cuts"), "12"), 12);
  EXPECT_EQ(parse_parameter_text(*find_parameter("strict"), "1"), true);
  EXPECT_EQ(parse_parameter_text(*find_parameter("strict"), "false"), false);
  EXPECT_EQ(parse_parameter_text(*find_parameter("epsilon"), "0.25"), 0.25);
  EXPECT_EQ(parse_parameter_text(*find_parameter("units"), "in"), "in");
  EXPECT_THROW(parse_parameter_text(*find_parameter("max_flip_cuts"), "12x"), ParameterError);
  EXPECT_THROW(parse_parameter_text(*find_parameter("epsilon"), "nan"), ParameterError);
  EXPECT_THROW(parse_parameter_text(*find_parameter("epsilon"), "1e400"), ParameterError);
  EXPECT_THROW(parse_parameter_text(*find_parameter("strict"), "yes"), ParameterError);
}

TEST(JobParameters, OpenApiParamsSchemaIsTheTable) {
  const json openapi = json::parse(source_file("server/api/openapi.json"));
  const json& properties = openapi.at("components").at("schemas").at("Params").at("properties");
  EXPECT_EQ(properties.size(), job_parameters().size());
  for (const Parameter& p : job_parameters()) {
    ASSERT_TRUE(properties.contains(p.name)) << p.name << " is missing; it should read " << openapi_schema(p).dump();
    EXPECT_EQ(properties.at(p.name), openapi_schema(p)) << p.name << " should read " << openapi_schema(p).dump();
  }
}

TEST(JobParameters, TypeScriptParamsInterfaceIsTheTable) {
  const std::string types = source_file("clients/js/flatcut.d.ts");
  const std::smatch block = [&] {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(types, m, std::regex(R"(export interface Params \{([^}]*)\})")));
    return m;
  }();
  const std::string body = block[1].str();
  std::map<std::string, std::string> declared;
  const std::regex member(R"((\w+)\?: ([^;]+);)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), member); it != std::sregex_iterator(); ++it) {
    declared[(*it)[1].str()] = (*it)[2].str();
  }
  EXPECT_EQ(declared.size(), job_parameters().size());
  for (const Parameter& p : job_parameters()) {
    std::string expected = p.type == ParameterType::boolean  ? "boolean"
                           : p.type == ParameterType::string ? "string"
                                                             : "number";
    if (!p.choices.empty()) {
      expected.clear();
      for (std::string_view choice : p.choices)
        expected += (expected.empty() ? "\"" : " | \"") + std::string(choice) + "\"";
    }
    EXPECT_EQ(declared[std::string(p.name)], expected) << p.name;
  }
}

// docs/parameters.md is this table; on a change the test writes the new text beside the build to copy.
TEST(JobParameters, DocsListTheTable) {
  std::string expected =
      "# Job parameters\n\n"
      "Generated from the parameter table (`document/job_parameters.cpp`) by the test that checks this file\n"
      "(`tests/document/job_parameters_test.cpp`). Each is a key of the JSON body's `params`, a query\n"
      "parameter of a raw upload, a field of the protobuf `JobParams`, and a flag of `flatcut`\n"
      "(`max_flip_cuts` is `--max-flip-cuts`; a boolean `strict` is `--strict` and `--no-strict`). Scope says\n"
      "which commands read it: intake (`info`, `cut`, `flatten`), cut (`cut`, `flatten`) or flatten.\n\n"
      "| name | type | default | allowed | scope | what it does |\n"
      "|---|---|---|---|---|---|\n";
  for (const Parameter& p : job_parameters()) {
    const json fallback = default_value(p);
    const std::string scope = p.scope == ParameterScope::intake ? "intake" : p.scope == ParameterScope::cut ? "cut" : "flatten";
    std::string help(p.help);
    if (!p.unit.empty()) help += " Unit: " + std::string(p.unit) + ".";
    expected += "| `" + std::string(p.name) + "` | " + type_name(p.type) + " | " +
                (fallback.is_null() ? "unset" : "`" + (fallback.is_string() ? fallback.get<std::string>() : fallback.dump()) + "`") +
                " | " + allowed_values(p) + " | " + scope + " | " + help + " |\n";
  }
  const std::string written = source_file("docs/parameters.md");
  if (written != expected) {
    std::ofstream(std::string(FLATCUT_BINARY_DIR) + "/parameters.md") << expected;
    ADD_FAILURE() << "docs/parameters.md is not the table; the table's text is in " << FLATCUT_BINARY_DIR << "/parameters.md";
  }
}

}  // namespace
}  // namespace flatcut::document
