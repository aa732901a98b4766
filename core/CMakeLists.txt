# The geometry library: no networking, no JSON. Linked by the command-line tool, the server, the tests,
# the benchmarks and the fuzzers.
add_library(flatcut_core
  errors.cpp
  algorithms/anderson_acceleration.cpp
  algorithms/cut_graph.cpp
  algorithms/distance_map.cpp
  algorithms/foldover_untangling.cpp
  algorithms/gaussian_curvature.cpp
  algorithms/huge_pages.cpp
  algorithms/nested_dissection.cpp
  algorithms/open_along_seams.cpp
  algorithms/overlap_split.cpp
  algorithms/pattern_layout.cpp
  algorithms/pattern_metrics.cpp
  algorithms/pattern_overlaps.cpp
  algorithms/planar_solver.cpp
  algorithms/seam_path.cpp
  algorithms/spring_flattening.cpp
  algorithms/symmetric_dirichlet.cpp
  io/mesh_reader.cpp
  io/obj_reader.cpp
  io/pattern_files.cpp
  io/off_reader.cpp
  io/ply_reader.cpp
  io/read_limits.cpp
  io/stl_reader.cpp
  io/text_scanner.cpp
  mesh/component_summary.cpp
  mesh/defect.cpp
  mesh/intake.cpp
  mesh/mesh_graph.cpp
  mesh/polygon_soup.cpp
  pipeline/cut_pipeline.cpp
  pipeline/flatten_pipeline.cpp
)
target_include_directories(flatcut_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Sparse systems from 30,000 unknowns are factorised by CHOLMOD (supernodal where it pays), whose dense blocks run on the
# system's BLAS (OpenBLAS from install-deps.sh).
find_package(CHOLMOD REQUIRED)
target_link_libraries(flatcut_core PUBLIC OpenMeshCore PRIVATE Eigen3::Eigen CHOLMOD::CHOLMOD flatcut_warnings)
