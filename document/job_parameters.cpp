#include "document/job_parameters.h"

#include "core/export/seam_allowance.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace flatcut::document {
namespace {

using json = nlohmann::json;

constexpr std::array<std::string_view, 4> strategy_choices{"strain", "curvature", "flips", "auto"};
constexpr std::array<std::string_view, 3> map_choices{"adaptive", "basic", "exact"};
constexpr std::array<std::string_view, 4> weld_choices{"auto", "tolerance", "exact", "off"};
constexpr std::array<std::string_view, 4> seams_from_choices{"none", "uv", "groups", "result"};
constexpr std::array<std::string_view, 4> paper_choices{"a4", "letter", "a0", "plotter"};
constexpr std::array<std::string_view, 3> rotation_choices{"0", "0,180", "0,90,180,270"};

// Iteration counts and cut budgets: past these a job would run for hours, never better.
constexpr double max_steps = 100000;
constexpr double max_cut_budget = 1024;

const std::array<Parameter, 41> table{{
    {.name = "strict",
     .type = ParameterType::boolean,
     .scope = ParameterScope::intake,
     .help = "Refuse any mesh defect (422) instead of repairing it.",
     .read = [](const JobSettings& s) -> json { return s.options.cut.intake.mode == IntakeMode::strict; },
     .write =
         [](JobSettings& s, const json& v) {
           s.options.cut.intake.mode = v.get<bool>() ? IntakeMode::strict : IntakeMode::repair;
         }},
    {.name = "weld",
     .type = ParameterType::string,
     .scope = ParameterScope::intake,
     .help = "auto: vertices stored at one position are welded where that joins boundary edges in pairs "
             "(an unwelded seam, an OBJ exported per panel) and makes no non-manifold edge or vertex, no "
             "collapsed or duplicate face and no non-orientable piece; the others stay apart "
             "(input.coincident_vertices_kept). tolerance: as auto, positions within weld_tolerance counting "
             "as one. exact: every vertex at a bit-identical position welded, whatever it makes. off: none "
             "welded. An STL is always welded exactly: its facets share no vertex as stored.",
     .choices = weld_choices,
     .read = [](const JobSettings& s) -> json { return to_string(s.options.cut.intake.weld); },
     .write = [](JobSettings& s, const json& v) { s.options.cut.intake.weld = *parse_weld_mode(v.get<std::string>()); }},
    {.name = "weld_tolerance",
     .type = ParameterType::number,
     .scope = ParameterScope::intake,
     .help = "With weld=tolerance: the largest distance between vertices welded as one, as a share of the "
             "bounding box's diagonal.",
     .minimum = 1e-12,
     .maximum = 0.01,
     .read = [](const JobSettings& s) -> json { return s.options.cut.intake.weld_tolerance; },
     .write = [](JobSettings& s, const json& v) { s.options.cut.intake.weld_tolerance = v.get<double>(); }},
    {.name = "seams",
     .type = ParameterType::string,
     .scope = ParameterScope::cut,
     .help = "Seams of your own, cut before any flatcut chooses (reason user in the result): paths "
             "separated by ;, each two or more points separated by commas, a point an input vertex id "
             "(from 0, as the result numbers them) or a 3D point x:y:z, which stands for the vertex nearest "
             "to it; consecutive points that are not neighbours are joined by the shortest edge path "
             "(the path's joined_gaps in the result says how many were); a closed path ends with its first point. 0,5,9;12,13,14,12 "
             "is an open and a closed path. Unset: none.",
     .max_length = 1u << 20,
     .form = "paths separated by ;, each two or more points separated by commas, a point a vertex id or x:y:z",
     .has_form = [](std::string_view text) { return parse_given_seams(text).has_value(); },
     .read = [](const JobSettings& s) -> json { return s.seams ? json(*s.seams) : json(nullptr); },
     .write =
         [](JobSettings& s, const json& v) {
           s.seams = v.get<std::string>();
           s.options.cut.given_seams = *parse_given_seams(*s.seams);
         }},
    {.name = "seams_from",
     .type = ParameterType::string,
     .scope = ParameterScope::cut,
     .help = "Seams the file carries, cut as your own are (reason file): uv, the boundaries of an OBJ's "
             "texture charts (an edge whose faces give an end different vt); groups, the boundaries between "
             "its o, g or usemtl names; none. With auto_cuts false the pieces are the file's panels. result: "
             "the seams of an earlier result (seams_result), cut again in a mesh of the same connectivity "
             "whose vertices have moved, and nothing else, so that it comes out in the same pieces.",
     .choices = seams_from_choices,
     .read = [](const JobSettings& s) -> json { return to_string(s.options.cut.seams_from); },
     .write = [](JobSettings& s, const json& v) { s.options.cut.seams_from = *parse_seams_from(v.get<std::string>()); }},
    {.name = "seams_result",
     .type = ParameterType::string,
     .scope = ParameterScope::cut,
     .help = "With seams_from result: the earlier result whose seams are cut again. On the service the "
             "earlier job's id (a job of the same API key that succeeded, whose result is still kept); for "
             "the CLI the file of its result document (the JSON flatcut flatten -o wrote). A mesh whose "
             "triangles are not the earlier ones is refused, naming the first that differs.",
     .max_length = 4096,
     .read = [](const JobSettings& s) -> json { return s.seams_result ? json(*s.seams_result) : json(nullptr); },
     .write = [](JobSettings& s, const json& v) { s.seams_result = v.get<std::string>(); }},
    {.name = "forbidden",
     .type = ParameterType::string,
     .scope = ParameterScope::cut,
     .help = "Regions no cut of flatcut's own may pass through (curvature, strain, flip, overlap; the cuts "
             "that make disks go round them where the topology lets them, and the result counts those that "
             "cannot in seams.forbidden_crossings): items separated by ;, each faces:IDS or vertices:IDS (input "
             "ids from 0, IDS separated by commas, a range as 0-99) or ball:x,y,z,r (the surface within r of "
             "the point). faces:0-99,120;ball:0,0,10,2.5 keeps faces 0 to 99 and 120 and the surface near "
             "(0, 0, 10) whole. A piece over the strain bound that holds some of it says so (bound-not-met: "
             "forbidden region). Your own seams may cross it. Unset: none.",
     .max_length = 1u << 20,
     .form = "items separated by ;, each faces:IDS, vertices:IDS (ids or ranges a-b, separated by commas) or ball:x,y,z,r",
     .has_form = [](std::string_view text) { return parse_forbidden_region(text).has_value(); },
     .read = [](const JobSettings& s) -> json { return s.forbidden ? json(*s.forbidden) : json(nullptr); },
     .write =
         [](JobSettings& s, const json& v) {
           s.forbidden = v.get<std::string>();
           s.options.cut.forbidden = *parse_forbidden_region(*s.forbidden);
         }},
    {.name = "symmetry",
     .type = ParameterType::string,
     .scope = ParameterScope::cut,
     .help = "A plane the mesh is its own mirror image across, as nx,ny,nz (through the origin) or "
             "nx,ny,nz,offset (the points x with n . x = offset, n taken at unit length): 1,0,0 for a body "
             "symmetric left to right in x. The mirror image of every seam is a seam too (yours, the file's "
             "and flatcut's own), mirrored pieces come out congruent, each reporting its mirror image "
             "(pieces[].mirror), and a piece across the plane comes out symmetric itself. The mesh must be "
             "symmetric vertex for vertex (each vertex's reflection within a hundredth of its shortest edge of "
             "another); one that is not is refused, naming a vertex that has no image. Unset: none.",
     .max_length = 256,
     .form = "nx,ny,nz or nx,ny,nz,offset",
     .has_form = [](std::string_view text) { return parse_symmetry_plane(text).has_value(); },
     .read = [](const JobSettings& s) -> json { return s.symmetry ? json(*s.symmetry) : json(nullptr); },
     .write =
         [](JobSettings& s, const json& v) {
           s.symmetry = v.get<std::string>();
           s.options.cut.symmetry = *parse_symmetry_plane(*s.symmetry);
         }},
    {.name = "epsilon_ratio",
     .type = ParameterType::number,
     .scope = ParameterScope::cut,
     .help = "Cut through the vertices whose curvature (eq. 2) exceeds this share of the largest: kappa > "
             "epsilon_ratio * kappa_max.",
     .minimum = 0.0,
     .maximum = 1.0,
     .exclusive_minimum = true,
     .read = [](const JobSettings& s) -> json { return s.options.cut.cut.epsilon_ratio; },
     .write = [](JobSettings& s, const json& v) { s.options.cut.cut.epsilon_ratio = v.get<double>(); }},
    {.name = "epsilon",
     .type = ParameterType::number,
     .scope = ParameterScope::cut,
     .help = "An absolute curvature threshold that replaces epsilon_ratio.",
     .unit = "1/length^2",
     .minimum = 0.0,
     .exclusive_minimum = true,
     .read = [](const JobSettings& s) -> json {
       return s.options.cut.cut.epsilon ? json(*s.options.cut.cut.epsilon) : json(nullptr);
     },
     .write = [](JobSettings& s, const json& v) { s.options.cut.cut.epsilon = v.get<double>(); }},
    {.name = "map",
     .type = ParameterType::string,
     .scope = ParameterScope::cut,
     .help = "The boundary distance map that orders the cuts and guides their paths: adaptive (the "
             "paper's), basic, or exact (Dijkstra).",
     .choices = map_choices,
     .read = [](const JobSettings& s) -> json { return to_string(s.options.cut.cut.map); },
     .write = [](JobSettings& s,
                 const json& v) { s.options.cut.cut.map = *parse_distance_map_method(v.get<std::string>()); }},
    {.name = "strategy",
     .type = ParameterType::string,
     .scope = ParameterScope::flatten,
     .help = "strain: disk cuts, then cuts from where a fast flattening stretches the surface past "
             "max_strain, a few rounds of them; curvature: cuts through high-curvature vertices only (the "
             "paper's section 4.2); flips: disk cuts, then cuts from flipped triangles (4.4); auto: both, but "
             "no curvature cuts where curvature is spread evenly (more than a tenth of the interior vertices, "
             "and more than 32, are candidates; the result's curvature.spread).",
     .choices = strategy_choices,
     .read = [](const JobSettings& s) -> json { return to_string(s.options.strategy); },
     .write = [](JobSettings& s, const json& v) { s.options.strategy = *parse_cut_strategy(v.get<std::string>()); }},
    {.name = "max_strain",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The strain bound: how much any direction of the surface may stretch or shrink in the pattern "
             "(0.05 is 5 %; woven fabric wants 0.02-0.03, knits 0.1). The strain strategy cuts until it holds; "
             "every result reports each piece against it.",
     .minimum = 0.0,
     .maximum = 1.0,
     .exclusive_minimum = true,
     .read = [](const JobSettings& s) -> json { return s.options.max_strain; },
     .write = [](JobSettings& s, const json& v) { s.options.max_strain = v.get<double>(); }},
    {.name = "max_strain_warp",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "A woven fabric's bound along its grain (the warp): with it or max_strain_weft the strain bound "
             "is the fabric's, each face held to both (its stretch along the grain's fibre, and across it) "
             "instead of max_strain in every direction, and each piece reports its warp and weft strain. "
             "The grain is the grain parameter's, or each piece's principal axis. Unset, with "
             "max_strain_weft set: max_strain.",
     .minimum = 0.0,
     .maximum = 1.0,
     .exclusive_minimum = true,
     .read = [](const JobSettings& s) -> json { return s.max_strain_warp ? json(*s.max_strain_warp) : json(nullptr); },
     .write = [](JobSettings& s, const json& v) { s.max_strain_warp = v.get<double>(); }},
    {.name = "max_strain_weft",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "A woven fabric's bound across its grain (the weft), as max_strain_warp is along it. Unset, with "
             "max_strain_warp set: max_strain.",
     .minimum = 0.0,
     .maximum = 1.0,
     .exclusive_minimum = true,
     .read = [](const JobSettings& s) -> json { return s.max_strain_weft ? json(*s.max_strain_weft) : json(nullptr); },
     .write = [](JobSettings& s, const json& v) { s.max_strain_weft = v.get<double>(); }},
    {.name = "strain_quantile",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The share of each piece's area on which max_strain must hold, so that a sliver triangle does "
             "not force a cut.",
     .minimum = 0.0,
     .maximum = 1.0,
     .exclusive_minimum = true,
     .read = [](const JobSettings& s) -> json { return s.options.strain_quantile; },
     .write = [](JobSettings& s, const json& v) { s.options.strain_quantile = v.get<double>(); }},
    {.name = "max_cuts",
     .type = ParameterType::integer,
     .scope = ParameterScope::flatten,
     .help = "Strain cuts added at most (strategy strain).",
     .minimum = 0.0,
     .maximum = max_cut_budget,
     .read = [](const JobSettings& s) -> json { return s.options.max_cuts; },
     .write = [](JobSettings& s, const json& v) { s.options.max_cuts = v.get<int>(); }},
    {.name = "min_dart_length",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "A strain cut shorter than this share of its piece's diameter (its 3D bounding box's diagonal) "
             "is not made: a cut that ends inside a piece is a dart (pattern.darts), and one this short "
             "is too short to sew (strategy strain).",
     .minimum = 0.0,
     .maximum = 1.0,
     .read = [](const JobSettings& s) -> json { return s.options.min_dart_length; },
     .write = [](JobSettings& s, const json& v) { s.options.min_dart_length = v.get<double>(); }},
    {.name = "min_piece_share",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "No split of a piece whose pattern overlaps itself leaves a part with less than this share of "
             "the surface's 3D area (0.01 is 1 %), so that no crumbs are made; such a piece keeps its "
             "overlap instead. The pieces the mesh itself or your seams make are kept as they are.",
     .minimum = 0.0,
     .maximum = 0.5,
     .read = [](const JobSettings& s) -> json { return s.options.min_piece_share; },
     .write = [](JobSettings& s, const json& v) { s.options.min_piece_share = v.get<double>(); }},
    {.name = "max_rounds",
     .type = ParameterType::integer,
     .scope = ParameterScope::flatten,
     .help = "Rounds of flattening and strain cuts at most (strategy strain). More rounds meet the bound on "
             "more pieces with more and longer seams (with max_cuts raised too); each costs a flattening.",
     .minimum = 1.0,
     .maximum = 100.0,
     .read = [](const JobSettings& s) -> json { return s.options.max_strain_rounds; },
     .write = [](JobSettings& s, const json& v) { s.options.max_strain_rounds = v.get<int>(); }},
    {.name = "max_flip_cuts",
     .type = ParameterType::integer,
     .scope = ParameterScope::flatten,
     .help = "Cuts from flipped triangles added at most (strategies flips and auto).",
     .minimum = 0.0,
     .maximum = max_cut_budget,
     .read = [](const JobSettings& s) -> json { return s.options.max_flip_cuts; },
     .write = [](JobSettings& s, const json& v) { s.options.max_flip_cuts = v.get<int>(); }},
    {.name = "unfold_iterations",
     .type = ParameterType::integer,
     .scope = ParameterScope::flatten,
     .help = "As-rigid-as-possible steps between the placement and the spring relaxation.",
     .minimum = 0.0,
     .maximum = max_steps,
     .read = [](const JobSettings& s) -> json { return s.options.flattening.unfold_iterations; },
     .write = [](JobSettings& s, const json& v) { s.options.flattening.unfold_iterations = v.get<int>(); }},
    {.name = "auto_cuts",
     .type = ParameterType::boolean,
     .scope = ParameterScope::flatten,
     .help = "false: no cut of flatcut's own choosing (strain, curvature, flip or overlap) beyond the ones "
             "that make every piece a disk, so that the pieces are the ones your seams make; each piece is "
             "still reported against the strain bound.",
     // seams_from result turns them off (flatten_options()), and the echo says so.
     .read = [](const JobSettings& s) -> json { return s.options.automatic_cuts && s.options.cut.seams_from != SeamsFrom::result; },
     .write = [](JobSettings& s, const json& v) { s.options.automatic_cuts = v.get<bool>(); }},
    {.name = "grain",
     .type = ParameterType::string,
     .scope = ParameterScope::flatten,
     .help = "The grain line: a 3D direction x,y,z for every piece, or FACE:x,y,z for the piece that holds "
             "input face FACE, items separated by ; (0,1,0;120:1,0,0 gives the piece of face 120 its own). "
             "Each piece is turned so that the direction, summed over its faces by area, runs along the "
             "pattern's y axis: the drawn grain line and the marker's strip length, along the warp; each piece reports its "
             "grain and how far the direction turns across it (spread_degrees). Unset: each piece by its "
             "principal axis, its length.",
     .max_length = 1u << 16,
     .form = "items separated by ;, each x,y,z or FACE:x,y,z",
     .has_form = [](std::string_view text) { return parse_grain(text).has_value(); },
     .read = [](const JobSettings& s) -> json { return s.grain ? json(*s.grain) : json(nullptr); },
     .write =
         [](JobSettings& s, const json& v) {
           s.grain = v.get<std::string>();
           s.options.grain = *parse_grain(*s.grain);
         }},
    {.name = "equal_seam_sides",
     .type = ParameterType::boolean,
     .scope = ParameterScope::flatten,
     .help = "Make the two sides of every seam equal in length, so that they can be sewn together: after "
             "the relaxation each cut edge's two copies are pulled to their common length by stiff springs "
             "(nine in ten of the t-shirt's seams then agree within 0.3 %). A piece where that would crush a "
             "triangle, or push it past the strain bound it met, keeps its sides as they were; metrics.seam_sides reports each seam's. false: each side as "
             "the relaxation leaves it.",
     .read = [](const JobSettings& s) -> json { return s.options.equal_seam_sides; },
     .write = [](JobSettings& s, const json& v) { s.options.equal_seam_sides = v.get<bool>(); }},
    {.name = "overlap_free",
     .type = ParameterType::boolean,
     .scope = ParameterScope::flatten,
     .help = "Lay out anew every piece whose outline crosses itself, so that none does and each can be cut "
             "from one sheet: the piece starts from Tutte's embedding and is relaxed with a scaffold, the "
             "free space around it triangulated, whose triangles may not flip (Jiang et al. 2017). The cow "
             "then has no crossing in 6 pieces at area distortion 0.061 (0.056 with 39 crossings in 8 "
             "pieces), at some 10-25 times the job's time. false: such pieces are split where they overlap.",
     .read = [](const JobSettings& s) -> json { return s.options.overlap_free; },
     .write = [](JobSettings& s, const json& v) { s.options.overlap_free = v.get<bool>(); }},
    {.name = "seam_stiffness",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The weight of the springs along the pieces' outlines (seams and hems) against the others in "
             "the spring relaxation: 1 weighs them alike; larger keeps each outline edge nearer its 3D length, "
             "so that each seam's two sides come out nearly equal (100: within 0.6 % on the t-shirt), at the "
             "price of more area distortion.",
     .minimum = 1.0,
     .maximum = 1e4,
     .read = [](const JobSettings& s) -> json { return s.options.flattening.outline_weight; },
     .write = [](JobSettings& s, const json& v) { s.options.flattening.outline_weight = v.get<double>(); }},
    {.name = "max_iterations",
     .type = ParameterType::integer,
     .scope = ParameterScope::flatten,
     .help = "Local-global steps of the final spring relaxation (eq. 4).",
     .minimum = 0.0,
     .maximum = max_steps,
     .read = [](const JobSettings& s) -> json { return s.options.flattening.max_iterations; },
     .write = [](JobSettings& s, const json& v) { s.options.flattening.max_iterations = v.get<int>(); }},
    {.name = "round_iterations",
     .type = ParameterType::integer,
     .scope = ParameterScope::flatten,
     .help = "Spring steps of each flip-cut round's flattening; the final pattern is relaxed by up to "
             "max_iterations more.",
     .minimum = 0.0,
     .maximum = max_steps,
     .read = [](const JobSettings& s) -> json { return s.options.round_iterations; },
     .write = [](JobSettings& s, const json& v) { s.options.round_iterations = v.get<int>(); }},
    {.name = "max_overlap_cuts",
     .type = ParameterType::integer,
     .scope = ParameterScope::flatten,
     .help = "Pieces split where their pattern overlaps itself, at most; 0 keeps the overlaps.",
     .minimum = 0.0,
     .maximum = max_cut_budget,
     .read = [](const JobSettings& s) -> json { return s.options.max_overlap_cuts; },
     .write = [](JobSettings& s, const json& v) { s.options.max_overlap_cuts = v.get<int>(); }},
    {.name = "injective_fallback",
     .type = ParameterType::boolean,
     .scope = ParameterScope::flatten,
     .help = "Remove the flips that flip cuts could not clear (untangled in place, or Tutte's embedding "
             "relaxed without flipping) instead of keeping them.",
     .read = [](const JobSettings& s) -> json { return s.options.injective_fallback; },
     .write = [](JobSettings& s, const json& v) { s.options.injective_fallback = v.get<bool>(); }},
    {.name = "units",
     .type = ParameterType::string,
     .scope = ParameterScope::flatten,
     .help = "The unit of the mesh's coordinates, carried into the result and the pattern files (mm, cm, m, in).",
     .max_length = 16,
     .read = [](const JobSettings& s) -> json { return s.units; },
     .write = [](JobSettings& s, const json& v) { s.units = v.get<std::string>(); }},
    {.name = "seam_allowance",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The seam allowance: the cut line drawn this far outside each piece's sew line in the SVG and "
             "DXF, in the result's units; 0 for none. Unset: 10 mm in the units (10 mm, 1 cm, 0.01 m, "
             "0.394 in), none in other units.",
     .unit = "length",
     .minimum = 0.0,
     .maximum = 1e6,
     .read = [](const JobSettings& s) -> json { return seam_allowance(s); },
     .write = [](JobSettings& s, const json& v) { s.seam_allowance = v.get<double>(); }},
    {.name = "hem_allowance",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The allowance of the surface's own boundary (hems, necklines, cuffs: the outline that is "
             "no seam), in the result's units. Unset: seam_allowance.",
     .unit = "length",
     .minimum = 0.0,
     .maximum = 1e6,
     .read = [](const JobSettings& s) -> json { return s.hem_allowance ? json(*s.hem_allowance) : json(nullptr); },
     .write = [](JobSettings& s, const json& v) { s.hem_allowance = v.get<double>(); }},
    {.name = "seam_allowances",
     .type = ParameterType::string,
     .scope = ParameterScope::flatten,
     .help = "Seams with an allowance of their own, as SEAM:WIDTH pairs (3:15,7:0), SEAM the seam's index "
             "in the result's seams.paths (the same mesh and parameters give the same seams, so a "
             "pattern can be submitted again with these), WIDTH in the result's units. Unset: none.",
     .max_length = 4096,
     .form = "SEAM:WIDTH pairs separated by commas (3:15,7:0), each seam from 0 to 1000000 once, each width from 0 to 1000000",
     .has_form = [](std::string_view text) { return parse_seam_allowances(text).has_value(); },
     .read = [](const JobSettings& s) -> json { return s.seam_allowances ? json(*s.seam_allowances) : json(nullptr); },
     .write = [](JobSettings& s, const json& v) { s.seam_allowances = v.get<std::string>(); }},
    {.name = "notch_spacing",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The distance between a seam's notches, measured from its start along each side, in the "
             "result's units; 0 for notches at the seams' ends only. Unset: 100 mm in the units, the ends "
             "only in other units.",
     .unit = "length",
     .minimum = 0.0,
     .maximum = 1e9,
     .read = [](const JobSettings& s) -> json { return notch_spacing(s); },
     .write = [](JobSettings& s, const json& v) { s.notch_spacing = v.get<double>(); }},
    {.name = "paper",
     .type = ParameterType::string,
     .scope = ParameterScope::flatten,
     .help = "The PDF's paper: a4, letter or a0 sheets, the pattern tiled over them after a cover page with "
             "a test square and a map of the tiles; or plotter, the whole pattern on one page.",
     .choices = paper_choices,
     .read = [](const JobSettings& s) -> json { return to_string(s.paper); },
     .write = [](JobSettings& s, const json& v) { s.paper = *parse_paper(v.get<std::string>()); }},
    {.name = "print_scale",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The PDF's printed length over the true length: 1 prints at true size, 0.5 at half.",
     .minimum = 0.0,
     .maximum = 100.0,
     .exclusive_minimum = true,
     .read = [](const JobSettings& s) -> json { return s.print_scale; },
     .write = [](JobSettings& s, const json& v) { s.print_scale = v.get<double>(); }},
    {.name = "nest_width",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The fabric's width, in the result's units: the pieces, with their seam allowance, are nested "
             "on a strip this wide (the marker: its length and material utilisation in the result, its SVG "
             "and DXF as result formats marker-svg and marker-dxf). 0 for no marker.",
     .unit = "length",
     .minimum = 0.0,
     .maximum = 1e9,
     .read = [](const JobSettings& s) -> json { return s.nest_width; },
     .write = [](JobSettings& s, const json& v) { s.nest_width = v.get<double>(); }},
    {.name = "nest_gap",
     .type = ParameterType::number,
     .scope = ParameterScope::flatten,
     .help = "The least distance between two pieces' cut lines in the marker, in the result's units. Unset: "
             "5 mm in the units, none in other units.",
     .unit = "length",
     .minimum = 0.0,
     .maximum = 1e9,
     .read = [](const JobSettings& s) -> json { return nest_options(s).gap; },
     .write = [](JobSettings& s, const json& v) { s.nest_gap = v.get<double>(); }},
    {.name = "nest_rotations",
     .type = ParameterType::string,
     .scope = ParameterScope::flatten,
     .help = "The turns, in degrees, the nesting may give a piece: 0 (none), 0,180 (half turns, which keep "
             "the grain along the strip) or 0,90,180,270 (the grain across it too).",
     .choices = rotation_choices,
     .read = [](const JobSettings& s) -> json { return s.nest_rotations; },
     .write = [](JobSettings& s, const json& v) { s.nest_rotations = v.get<std::string>(); }},
}};

std::string number_text(double value) {
  if (value == std::floor(value) && std::abs(value) < 1e15) return std::to_string(static_cast<long long>(value));
  json text = value;
  return text.dump();
}

std::string choice_list(std::span<const std::string_view> choices) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) out += i + 1 == choices.size() ? " or " : ", ";
    out += choices[i];
  }
  return out;
}

[[noreturn]] void wrong_type(const Parameter& p) {
  throw ParameterError(ErrorCode::invalid_parameter_type, std::string(p.name),
                       "parameter '" + std::string(p.name) + "' must be " + allowed_values(p));
}

[[noreturn]] void out_of_range(const Parameter& p) {
  throw ParameterError(ErrorCode::invalid_parameter, std::string(p.name),
                       "parameter '" + std::string(p.name) + "' must be " + allowed_values(p));
}

bool printable_word(const std::string& text, std::size_t max_length) {
  return !text.empty() && text.size() <= max_length &&
         std::all_of(text.begin(), text.end(), [](char c) { return c > ' ' && c < 127; });
}

}  // namespace

std::span<const Parameter> job_parameters() { return table; }

const Parameter* find_parameter(std::string_view name) {
  const auto found = std::find_if(table.begin(), table.end(), [name](const Parameter& p) { return p.name == name; });
  return found == table.end() ? nullptr : &*found;
}

json default_value(const Parameter& parameter) { return parameter.read(JobSettings{}); }

namespace {

// `millimetres` in the settings' units, or 0 in units other than mm, cm, m and in.
double in_units(const JobSettings& settings, double millimetres) {
  const std::optional<double> length = millimetres_per_unit(settings.units);
  return length ? millimetres / *length : 0.0;
}

}  // namespace

double seam_allowance(const JobSettings& settings) { return settings.seam_allowance.value_or(in_units(settings, 10.0)); }

std::map<std::size_t, double> seam_allowance_overrides(const JobSettings& settings) {
  if (!settings.seam_allowances) return {};
  return parse_seam_allowances(*settings.seam_allowances).value();  // checked when it was set
}

std::optional<std::map<std::size_t, double>> parse_seam_allowances(std::string_view text) {
  std::map<std::size_t, double> widths;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    const std::string_view pair = text.substr(at, end - at);
    const std::size_t colon = pair.find(':');
    if (colon == std::string_view::npos) return std::nullopt;
    std::size_t seam = 0;
    double width = 0.0;
    const auto [seam_end, seam_error] = std::from_chars(pair.data(), pair.data() + colon, seam);
    const auto [width_end, width_error] = std::from_chars(pair.data() + colon + 1, pair.data() + pair.size(), width);
    if (seam_error != std::errc() || seam_end != pair.data() + colon || width_error != std::errc() ||
        width_end != pair.data() + pair.size() || seam > 1'000'000 || !(width >= 0.0 && width <= 1e6) ||
        !widths.emplace(seam, width).second) {
      return std::nullopt;
    }
    at = end + 1;
  }
  return widths;
}

namespace {

// Whether `part` is, whole, a number of value's type (from_chars: no sign for unsigned, no spaces),
// read into `value`. The seams', forbidden region's and grain's text forms are read with it.
template <typename Number>
bool read_number(std::string_view part, Number& value) {
  const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
  return error == std::errc() && end == part.data() + part.size() && !part.empty();
}

}  // namespace

std::optional<std::vector<GivenSeam>> parse_given_seams(std::string_view text) {
  std::vector<GivenSeam> seams;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    const std::string_view path = text.substr(at, end - at);
    GivenSeam seam;
    for (std::size_t p = 0; p <= path.size();) {
      const std::size_t point_end = std::min(path.find(',', p), path.size());
      const std::string_view point = path.substr(p, point_end - p);
      GivenSeamPoint given;
      if (point.find(':') == std::string_view::npos) {
        std::uint64_t vertex = 0;
        if (!read_number(point, vertex)) return std::nullopt;
        given.vertex = vertex;
      } else {
        const std::size_t first = point.find(':'), second = point.find(':', first + 1);
        if (second == std::string_view::npos || point.find(':', second + 1) != std::string_view::npos ||
            !read_number(point.substr(0, first), given.point[0]) || !read_number(point.substr(first + 1, second - first - 1), given.point[1]) ||
            !read_number(point.substr(second + 1), given.point[2]) || !std::isfinite(given.point[0]) ||
            !std::isfinite(given.point[1]) || !std::isfinite(given.point[2])) {
          return std::nullopt;
        }
      }
      seam.push_back(given);
      p = point_end + 1;
    }
    if (seam.size() < 2) return std::nullopt;
    seams.push_back(std::move(seam));
    at = end + 1;
  }
  return seams;
}

std::optional<std::string> given_seams_text(const json& paths) {
  if (!paths.is_array() || paths.empty()) return std::nullopt;
  std::string text;
  for (const json& path : paths) {
    if (!path.is_array()) return std::nullopt;
    if (!text.empty()) text += ';';
    for (std::size_t k = 0; k < path.size(); ++k) {
      const json& point = path[k];
      if (k > 0) text += ',';
      if (point.is_number_unsigned()) {
        text += std::to_string(point.get<std::uint64_t>());
      } else if (point.is_array() && point.size() == 3 && std::all_of(point.begin(), point.end(), [](const json& c) { return c.is_number(); })) {
        for (std::size_t i = 0; i < 3; ++i) {
          char number[32];
          text.append(number, std::to_chars(number, number + sizeof number, point[i].get<double>()).ptr);
          if (i < 2) text += ':';
        }
      } else {
        return std::nullopt;
      }
    }
  }
  return text;
}

std::optional<std::vector<GivenGrain>> parse_grain(std::string_view text) {
  std::vector<GivenGrain> grain;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    std::string_view item = text.substr(at, end - at);
    GivenGrain given;
    if (const std::size_t colon = item.find(':'); colon != std::string_view::npos) {
      std::uint64_t face = 0;
      if (!read_number(item.substr(0, colon), face)) return std::nullopt;
      given.face = face;
      item = item.substr(colon + 1);
    }
    const std::size_t first = item.find(','), second = item.find(',', first + 1);
    if (first == std::string_view::npos || second == std::string_view::npos || item.find(',', second + 1) != std::string_view::npos ||
        !read_number(item.substr(0, first), given.direction[0]) || !read_number(item.substr(first + 1, second - first - 1), given.direction[1]) ||
        !read_number(item.substr(second + 1), given.direction[2])) {
      return std::nullopt;
    }
    const double length = std::sqrt(dot(given.direction, given.direction));
    if (!std::isfinite(length) || !(length > 0.0)) return std::nullopt;
    grain.push_back(given);
    at = end + 1;
  }
  return grain;
}

std::optional<SymmetryPlane> parse_symmetry_plane(std::string_view text) {
  std::array<double, 4> numbers{0.0, 0.0, 0.0, 0.0};
  std::size_t count = 0;
  for (std::size_t at = 0; at <= text.size(); ++count) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    if (count == numbers.size() || !read_number(text.substr(at, end - at), numbers[count]) || !std::isfinite(numbers[count])) {
      return std::nullopt;
    }
    at = end + 1;
  }
  const Vec3 normal{numbers[0], numbers[1], numbers[2]};
  const double length = std::sqrt(dot(normal, normal));
  if (count < 3 || !std::isfinite(length) || !(length > 0.0)) return std::nullopt;
  return SymmetryPlane{normal, numbers[3]};
}

std::optional<ForbiddenRegion> parse_forbidden_region(std::string_view text) {
  ForbiddenRegion region;
  // Splits `list` at commas and hands each part to `take`; false if any part is refused.
  const auto each_part = [](std::string_view list, auto take) {
    for (std::size_t at = 0; at <= list.size();) {
      const std::size_t end = std::min(list.find(',', at), list.size());
      if (!take(list.substr(at, end - at))) return false;
      at = end + 1;
    }
    return true;
  };
  const auto id_range = [&](std::string_view part, std::vector<IdRange>& into) {
    IdRange range;
    const std::size_t dash = part.find('-');
    if (dash == std::string_view::npos) {
      if (!read_number(part, range.first)) return false;
      range.last = range.first;
    } else if (!read_number(part.substr(0, dash), range.first) || !read_number(part.substr(dash + 1), range.last) || range.last < range.first) {
      return false;
    }
    into.push_back(range);
    return true;
  };
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    const std::string_view item = text.substr(at, end - at);
    const std::size_t colon = item.find(':');
    if (colon == std::string_view::npos) return std::nullopt;
    const std::string_view kind = item.substr(0, colon), list = item.substr(colon + 1);
    if (kind == "faces") {
      if (!each_part(list, [&](std::string_view part) { return id_range(part, region.faces); })) return std::nullopt;
    } else if (kind == "vertices") {
      if (!each_part(list, [&](std::string_view part) { return id_range(part, region.vertices); })) return std::nullopt;
    } else if (kind == "ball") {
      std::vector<double> values;
      if (!each_part(list, [&](std::string_view part) {
            double value = 0.0;
            if (!read_number(part, value) || !std::isfinite(value)) return false;
            values.push_back(value);
            return true;
          })) {
        return std::nullopt;
      }
      if (values.size() != 4 || !(values[3] > 0.0)) return std::nullopt;
      region.balls.push_back({{values[0], values[1], values[2]}, values[3]});
    } else {
      return std::nullopt;
    }
    at = end + 1;
  }
  return region;
}

PatternView pattern_view(const JobSettings& settings, const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened,
                         std::span<const Vec3> positions, std::span<const Vec2> uv, const PatternMetrics& metrics,
                         const std::string& job) {
  return {graph,       cut, opened, positions, uv, metrics, settings.units, seam_allowance(settings), notch_spacing(settings),
          job,         settings.hem_allowance, seam_allowance_overrides(settings), settings.options.max_strain};
}

PatternView pattern_view(const JobSettings& settings, const FlattenJobResult& result, const std::string& job) {
  return pattern_view(settings, result.cut.graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv,
                      result.metrics, job);
}

double notch_spacing(const JobSettings& settings) { return settings.notch_spacing.value_or(in_units(settings, 100.0)); }

PrintOptions print_options(const JobSettings& settings) { return {settings.paper, settings.print_scale}; }

NestOptions nest_options(const JobSettings& settings) {
  NestOptions options;
  options.width = settings.nest_width;
  options.gap = settings.nest_gap.value_or(in_units(settings, 5.0));
  options.rotations.clear();
  const std::string_view turns = settings.nest_rotations;  // one of rotation_choices
  for (std::size_t at = 0; at <= turns.size();) {
    const std::size_t end = std::min(turns.find(',', at), turns.size());
    options.rotations.push_back(std::stod(std::string(turns.substr(at, end - at))));
    at = end + 1;
  }
  return options;
}

FlattenJobOptions flatten_options(const JobSettings& settings) {
  FlattenJobOptions options = settings.options;
  // Each cut line reaches at most a mitre's length of the widest allowance out.
  double widest = std::max(seam_allowance(settings), settings.hem_allowance.value_or(0.0));
  for (const auto& [seam, width] : seam_allowance_overrides(settings)) widest = std::max(widest, width);
  options.layout.min_gap = 2 * SeamAllowance{}.miter_limit * widest;
  // The earlier result's seams, and nothing else: its pieces again.
  if (options.cut.seams_from == SeamsFrom::result) options.automatic_cuts = false;
  if (settings.max_strain_warp || settings.max_strain_weft) {
    options.fabric = FabricBound{settings.max_strain_warp.value_or(options.max_strain), settings.max_strain_weft.value_or(options.max_strain)};
  }
  return options;
}

EarlierSeams earlier_seams(const json& result) {
  const auto refuse = [](const std::string& what) {
    throw Error(ErrorCode::invalid_parameter, "seams_result: the earlier result is not a flatcut result document: " + what);
  };
  const auto whole_numbers = [&](const json& values, const char* where) {
    if (!values.is_array()) refuse(std::string(where) + " is not an array");
    std::vector<std::uint64_t> numbers;
    numbers.reserve(values.size());
    for (const json& value : values) {
      if (!value.is_number_unsigned()) refuse(std::string(where) + " holds something other than vertex ids");
      numbers.push_back(value.get<std::uint64_t>());
    }
    return numbers;
  };
  if (!result.is_object() || !result.contains("seams") || !result.contains("pattern")) refuse("it has no seams and pattern");
  EarlierSeams earlier;
  const json& paths = result["seams"].value("paths", json());
  if (!paths.is_array()) refuse("seams.paths is not an array");
  for (const json& path : paths) {
    if (!path.is_object() || !path.contains("vertices")) refuse("a seam path has no vertices");
    GivenSeam seam;
    for (std::uint64_t v : whole_numbers(path["vertices"], "a seam path's vertices")) seam.push_back({v, {}});
    if (seam.size() < 2) refuse("a seam path has fewer than two vertices");
    earlier.paths.push_back(std::move(seam));
  }
  const json& pattern = result["pattern"];
  if (!pattern.is_object()) refuse("pattern is not an object");
  const std::vector<std::uint64_t> source = whole_numbers(pattern.value("source_vertex", json()), "pattern.source_vertex");
  const json& faces = pattern.value("faces", json());
  if (!faces.is_array()) refuse("pattern.faces is not an array");
  earlier.triangles.reserve(faces.size());
  for (const json& face : faces) {
    const std::vector<std::uint64_t> corners = whole_numbers(face, "a face of pattern.faces");
    if (corners.size() != 3) refuse("a face of pattern.faces does not have three vertices");
    std::array<std::uint64_t, 3> triangle{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (corners[i] >= source.size()) refuse("pattern.faces names a vertex pattern.source_vertex does not have");
      triangle[i] = source[corners[i]];
    }
    earlier.triangles.push_back(triangle);
  }
  return earlier;
}

std::string flag_of(const Parameter& parameter) {
  std::string flag = "--" + std::string(parameter.name);
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

std::string allowed_values(const Parameter& p) {
  switch (p.type) {
    case ParameterType::boolean:
      return "true or false";
    case ParameterType::string:
      if (!p.choices.empty()) return choice_list(p.choices);
      if (!p.form.empty()) return std::string(p.form);
      return "1 to " + std::to_string(p.max_length) + " printable ASCII characters without spaces";
    case ParameterType::integer:
    case ParameterType::number: {
      std::string out = p.type == ParameterType::integer ? "a whole number" : "a finite number";
      if (p.minimum && p.maximum) {
        out += p.exclusive_minimum ? " over " + number_text(*p.minimum) + " and at most " + number_text(*p.maximum)
                                   : " from " + number_text(*p.minimum) + " to " + number_text(*p.maximum);
      } else if (p.minimum) {
        out += (p.exclusive_minimum ? " over " : " of at least ") + number_text(*p.minimum);
      }
      return out;
    }
  }
  return {};
}

void apply_parameter(JobSettings& settings, const Parameter& p, const json& value) {
  switch (p.type) {
    case ParameterType::boolean:
      if (!value.is_boolean()) wrong_type(p);
      break;
    case ParameterType::string:
      if (!value.is_string()) wrong_type(p);
      if (!p.choices.empty()) {
        if (std::find(p.choices.begin(), p.choices.end(), value.get<std::string>()) == p.choices.end()) out_of_range(p);
      } else if (!printable_word(value.get<std::string>(), p.max_length) || (p.has_form && !p.has_form(value.get<std::string>()))) {
        out_of_range(p);
      }
      break;
    case ParameterType::integer: {
      if (!value.is_number_integer()) wrong_type(p);
      // Signed and unsigned storage both: compare without wrapping.
      const double number = value.is_number_unsigned() ? static_cast<double>(value.get<std::uint64_t>())
                                                       : static_cast<double>(value.get<std::int64_t>());
      if ((p.minimum && number < *p.minimum) || (p.maximum && number > *p.maximum)) out_of_range(p);
      break;
    }
    case ParameterType::number: {
      if (!value.is_number()) wrong_type(p);
      const double number = value.get<double>();
      if (!std::isfinite(number)) wrong_type(p);
      const bool below = p.minimum && (p.exclusive_minimum ? number <= *p.minimum : number < *p.minimum);
      if (below || (p.maximum && number > *p.maximum)) out_of_range(p);
      break;
    }
  }
  p.write(settings, value);
}

void apply_parameters(JobSettings& settings, const json& params) {
  if (!params.is_object()) throw Error(ErrorCode::invalid_envelope, "'params' must be a JSON object");
  for (const auto& [name, value] : params.items()) {
    const Parameter* parameter = find_parameter(name);
    if (parameter == nullptr) {
      throw ParameterError(ErrorCode::unknown_parameter, name, "unknown parameter '" + name + "'");
    }
    apply_parameter(settings, *parameter, value);
  }
}

json parse_parameter_text(const Parameter& p, std::string_view text) {
  const char* const begin = text.data();
  const char* const end = text.data() + text.size();
  switch (p.type) {
    case ParameterType::string:
      return std::string(text);
    case ParameterType::boolean:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      break;
    case ParameterType::integer: {
      std::int64_t parsed = 0;
      const auto [stop, error] = std::from_chars(begin, end, parsed);
      if (error == std::errc() && stop == end) return parsed;
      break;
    }
    case ParameterType::number: {
      double parsed = 0;
      const auto [stop, error] = std::from_chars(begin, end, parsed);
      if (error == std::errc() && stop == end && std::isfinite(parsed)) return parsed;
      break;
    }
  }
  wrong_type(p);
}

}  // namespace flatcut::document
