# The geometry library: no networking, no JSON. Linked by the command-line tool, the server, the tests,
# the benchmarks and the fuzzers. Its folders: mesh (the mesh and its intake), io (the strict readers),
# cut (curvature, distance maps, seams, opening), flatten (the flattening's steps), pattern (layout,
# metrics, overlaps), numerics (solvers), export (pattern files), platform (memory tuning), pipeline
# (the cut and flatten jobs end to end).
add_library(flatcut_core
  cut/cut_graph.cpp
  cut/mirror_symmetry.cpp
  cut/file_seams.cpp
  cut/forbidden_region.cpp
  cut/given_seams.cpp
  cut/distance_map.cpp
  cut/earlier_seams.cpp
  cut/gaussian_curvature.cpp
  cut/open_along_seams.cpp
  cut/overlap_split.cpp
  cut/seam_path.cpp
  cut/seam_smoothness.cpp
  cut/strain_cuts.cpp
  errors.cpp
  export/dxf_files.cpp
  export/marker_files.cpp
  export/pattern_drawing.cpp
  export/pattern_files.cpp
  export/pattern_print.cpp
  export/seam_allowance.cpp
  flatten/conformal_map.cpp
  flatten/flip_removal.cpp
  flatten/foldover_untangling.cpp
  flatten/piece_layout.cpp
  flatten/placement.cpp
  flatten/rigid_map.cpp
  flatten/spring_flattening.cpp
  flatten/spring_relaxation.cpp
  flatten/symmetric_dirichlet.cpp
  flatten/tutte_embedding.cpp
  flatten/unfolding.cpp
  io/mesh_reader.cpp
  io/obj_reader.cpp
  io/off_reader.cpp
  io/ply_reader.cpp
  io/read_limits.cpp
  io/stl_reader.cpp
  io/text_scanner.cpp
  mesh/component_summary.cpp
  mesh/defect.cpp
  mesh/intake.cpp
  mesh/intake_collapse.cpp
  mesh/intake_topology.cpp
  mesh/intake_weld.cpp
  mesh/mesh_graph.cpp
  mesh/polygon_soup.cpp
  numerics/anderson_acceleration.cpp
  numerics/nested_dissection.cpp
  numerics/planar_solver.cpp
  pattern/darts.cpp
  pattern/face_strain.cpp
  pattern/pattern_layout.cpp
  pattern/pattern_metrics.cpp
  pattern/pattern_overlaps.cpp
  pattern/seam_notches.cpp
  pipeline/cut_pipeline.cpp
  pipeline/flatten_pipeline.cpp
  platform/huge_pages.cpp
)
target_include_directories(flatcut_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Sparse systems from 30,000 unknowns are factorised by CHOLMOD (supernodal where it pays), whose dense blocks run on the
# system's BLAS (OpenBLAS from install-deps.sh).
find_package(CHOLMOD REQUIRED)
# The seam allowance's offsetting (export/seam_allowance.cpp).
find_package(Polyclipping REQUIRED)
# Both DXF kinds (export/dxf_files.cpp).
find_package(Dxflib REQUIRED)
# The tiled PDF (export/pattern_print.cpp).
find_package(Cairo REQUIRED)
# The free space around a piece triangulated (flatten/scaffold.cpp): CGAL's constrained Delaunay
# triangulation, header-only, apart: CGAL compiles with -frounding-math, which must not change the rest's
# arithmetic.
find_package(CGAL 5.5 REQUIRED)
add_library(flatcut_scaffold STATIC flatten/scaffold.cpp)
set_target_properties(flatcut_scaffold PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(flatcut_scaffold PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flatcut_scaffold PRIVATE CGAL::CGAL flatcut_warnings)
# The marker's nesting (export/marker_nesting.cpp), apart: libnest2d 5.0 does not compile as C++20.
find_package(Nest2D REQUIRED)
add_library(flatcut_nesting STATIC export/marker_nesting.cpp)
set_target_properties(flatcut_nesting PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(flatcut_nesting PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flatcut_nesting PRIVATE Nest2D::Nest2D flatcut_warnings)
target_link_libraries(flatcut_core PUBLIC OpenMeshCore PRIVATE Eigen3::Eigen CHOLMOD::CHOLMOD Polyclipping::Polyclipping Dxflib::Dxflib
                      Cairo::Cairo flatcut_scaffold flatcut_nesting flatcut_warnings)
