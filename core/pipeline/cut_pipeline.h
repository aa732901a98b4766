// A cut job end to end: intake, flat arrays, curvature, seams, opening. The command-line tool and the
// service call this and only turn its result into their own formats.
#pragma once

#include "core/cut/cut_graph.h"
#include "core/cut/earlier_seams.h"
#include "core/cut/file_seams.h"
#include "core/cut/forbidden_region.h"
#include "core/cut/gaussian_curvature.h"
#include "core/cut/mirror_symmetry.h"
#include "core/cut/open_along_seams.h"
#include "core/mesh/intake.h"
#include "core/mesh/mesh_graph.h"

namespace flatcut {

struct CutJobOptions {
  IntakeOptions intake;
  CurvatureOptions curvature;
  CutOptions cut;
  std::vector<GivenSeam> given_seams;  // the user's seams (given_seams.h), cut first; none by default
  SeamsFrom seams_from = SeamsFrom::none;  // the file's panel boundaries cut too (file_seams.h)
  // With seams_from result: the earlier result's seams, cut after the user's (earlier_seams.h).
  std::optional<EarlierSeams> earlier;
  ForbiddenRegion forbidden;  // where no cut flatcut chooses may pass (forbidden_region.h); none by default
  // A plane the mesh is its own mirror image across: the cut is made its own image too
  // (mirror_symmetry.h); none by default.
  std::optional<SymmetryPlane> symmetry;
};

struct StageTimings {  // milliseconds of wall time
  double load = 0.0;       // intake (validation, repair, building the mesh and its arrays)
  double curvature = 0.0;
  double map = 0.0;        // the candidates' first boundary distance map (part of `cut`; 0 without candidates)
  double cut = 0.0;        // seams and opening, maps included
  double total = 0.0;
};

struct CutJobResult {
  IntakeResult intake;
  MeshGraph graph;
  std::vector<double> kappa;  // per mesh vertex
  std::vector<PlacedSeam> given;  // the given seams as placed on the mesh, in their order, then the file's
  CutGraph cut;
  OpenedMesh opened;
  std::optional<MeshMirror> mirror;  // with options.symmetry: the mesh paired with its mirror image
  StageTimings timings;
};

// The intake's options for a cut job: options.intake, pairing the sheets at an edge of three or more
// faces by their texture charts with seams_from uv.
IntakeOptions intake_options(const CutJobOptions& options);

// Throws what build_mesh() throws for a refused mesh.
CutJobResult run_cut_job(const PolygonSoup& soup, const CutJobOptions& options = {});

// The user's seams and the file's or the earlier result's, placed on the intake's mesh (`graph` its
// graph), in that order. Throws Error(invalid_parameter) as place_given_seams(), file_seams() and
// place_earlier_seams() do, and for seams_from result without an earlier result or one without it.
std::vector<PlacedSeam> place_seams(const PolygonSoup& soup, const SurfaceMesh& mesh, const MeshGraph& graph,
                                    const CutJobOptions& options);

// The forbidden region's vertices on the intake's mesh (per vertex; empty when there is no region).
// Throws Error(invalid_parameter) as forbidden_vertices() does.
std::vector<bool> place_forbidden(const PolygonSoup& soup, const SurfaceMesh& mesh, const MeshGraph& graph,
                                  const CutJobOptions& options);

// With options.symmetry, the mesh's mirror pairing (mirror_mesh()), which throws Error(invalid_parameter)
// for a mesh that is not its own mirror image; none without.
std::optional<MeshMirror> place_symmetry(const SurfaceMesh& mesh, const MeshGraph& graph, const CutJobOptions& options);

}  // namespace flatcut
