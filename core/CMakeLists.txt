# The geometry library: no networking, no JSON. Linked by the command-line tool, the server, the tests,
# the benchmarks and the fuzzers.
add_library(flatcut_core
  errors.cpp
  io/mesh_reader.cpp
  io/obj_reader.cpp
  io/off_reader.cpp
  io/ply_reader.cpp
  io/read_limits.cpp
  io/stl_reader.cpp
  io/text_scanner.cpp
  mesh/defect.cpp
  mesh/intake.cpp
  mesh/polygon_soup.cpp
)
target_include_directories(flatcut_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flatcut_core PUBLIC OpenMeshCore PRIVATE flatcut_warnings)
