find_package(GTest REQUIRED)
include(GoogleTest)

# Each test's limit: a guard against hangs (sanitized builds run several times slower), not a timing.
set(FLATCUT_TEST_TIMEOUT 600 CACHE STRING "Seconds any one test may run")

# A GoogleTest suite from tests/GROUP/NAME.cpp, linked with LIBRARIES and labelled GROUP, so that
# `ctest -L GROUP` (and the presets) run one group: core, document, cli, service, clients, deploy.
function(flatcut_test group name)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "LIBRARIES")
  add_executable(${name} ${group}/${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest_main GTest::gmock flatcut_warnings)
  target_compile_definitions(${name} PRIVATE
    FLATCUT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FLATCUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLATCUT_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${group} TIMEOUT ${FLATCUT_TEST_TIMEOUT})
endfunction()

# The core library alone: readers, intake, cutting, flattening, numerics, pattern files.
foreach(name
    errors_test text_scanner_test obj_reader_test off_reader_test ply_reader_test stl_reader_test
    mesh_reader_test written_by_openmesh_test seam_allowance_test seam_notches_test intake_test intake_weld_test intake_collapse_test real_meshes_test gaussian_curvature_test distance_map_test seam_path_test seam_smoothness_test
    cut_graph_test given_seams_test forbidden_region_test mirror_symmetry_test earlier_seams_test file_seams_test open_along_seams_test cut_pipeline_test pattern_layout_test planar_solver_test anderson_acceleration_test
    nested_dissection_test spring_flattening_test scaffold_test symmetric_dirichlet_test foldover_untangling_test
    flatten_pipeline_test pattern_metrics_test grid_pairs_test huge_pages_test pattern_overlaps_test lbfgs_test
    overlap_split_test darts_test pattern_files_test pattern_print_test marker_nesting_test face_strain_test conformal_map_test unfolding_test strain_cuts_test)
  flatcut_test(core ${name} LIBRARIES flatcut_core)
endforeach()

# The parameter table and the result document.
foreach(name job_parameters_test stored_pattern_test)
  flatcut_test(document ${name} LIBRARIES flatcut_document)
endforeach()

# The command-line tool, run as a user runs it.
foreach(name cli_info_test cli_cut_test cli_flatten_test)
  flatcut_test(cli ${name} LIBRARIES flatcut_document)
  target_compile_definitions(${name} PRIVATE FLATCUT_CLI="$<TARGET_FILE:flatcut>")
  add_dependencies(${name} flatcut)
endforeach()

# Debian's python3 (numpy, shapely, ezdxf and yaml come from Debian packages).
find_program(FLATCUT_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

# The CLI's result document and pattern files against a recomputation that shares no code with flatcut
# (tests/check/check_pattern.py: numpy, and shapely's clipping for overlaps and crossings), on meshes that
# give every metric something to measure: crossings and overlaps (cow, camelhead, longsleeve's crumbs),
# a closed cube, the open hemisphere, a garment, handles (fertility), other units and strategies.
set(check_pattern ${FLATCUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check/check_pattern.py $<TARGET_FILE:flatcut>)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME check_pattern_cow COMMAND ${check_pattern} ${data}/cow.obj)
add_test(NAME check_pattern_cow_curvature_cm COMMAND ${check_pattern} ${data}/cow.obj --strategy curvature --units cm)
add_test(NAME check_pattern_cow_with_flips COMMAND ${check_pattern} ${data}/cow.obj --no-injective-fallback --round-iterations 3 --epsilon 2)
add_test(NAME check_pattern_hemisphere COMMAND ${check_pattern} ${data}/hemisphere.off)
add_test(NAME check_pattern_cube COMMAND ${check_pattern} ${data}/cube.obj)
add_test(NAME check_pattern_tshirt COMMAND ${check_pattern} ${data}/tshirt.obj --nest-width 300)
# Hems and three seams with allowances of their own (one of them none).
add_test(NAME check_pattern_tshirt_allowances COMMAND ${check_pattern} ${data}/tshirt.obj --hem-allowance 20 --seam-allowances 0:25,1:0,5:4)
# A constructed rectangle, 500 x 300 mm in 10 x 6 squares, each split in two: flat, so its pattern is
# itself, one piece, and its cut line a 520 x 320 mm rectangle; nested across a 1,500 mm fabric.
set(rectangle_obj "# a 500 x 300 mm rectangle, written by tests/CMakeLists.txt\n")
foreach(j RANGE 6)
  foreach(i RANGE 10)
    math(EXPR x "${i} * 50")
    math(EXPR y "${j} * 50")
    string(APPEND rectangle_obj "v ${x} ${y} 0\n")
  endforeach()
endforeach()
foreach(j RANGE 5)
  foreach(i RANGE 9)
    math(EXPR a "${j} * 11 + ${i} + 1")
    math(EXPR b "${a} + 1")
    math(EXPR c "${a} + 12")
    math(EXPR d "${a} + 11")
    string(APPEND rectangle_obj "f ${a} ${b} ${c}\nf ${a} ${c} ${d}\n")
  endforeach()
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/rectangle.obj "${rectangle_obj}")
add_test(NAME check_pattern_rectangle COMMAND ${check_pattern} ${CMAKE_CURRENT_BINARY_DIR}/rectangle.obj --nest-width 1500)
add_test(NAME check_pattern_fertility COMMAND ${check_pattern} ${data}/fertility.off)
add_test(NAME check_pattern_camelhead COMMAND ${check_pattern} ${data}/camelhead.off --units in)
add_test(NAME check_pattern_longsleeve COMMAND ${check_pattern} ${data}/longsleeve.obj --strategy flips --no-injective-fallback --nest-width 300)
# The checker itself: it must name each figure or file damaged by a little.
add_test(NAME check_pattern_catches_damage
         COMMAND ${FLATCUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check/check_pattern_test.py $<TARGET_FILE:flatcut> ${data}/cow.obj)
set_tests_properties(check_pattern_cow check_pattern_cow_curvature_cm check_pattern_cow_with_flips check_pattern_hemisphere check_pattern_cube
                     check_pattern_tshirt check_pattern_rectangle check_pattern_fertility check_pattern_camelhead check_pattern_longsleeve
                     check_pattern_catches_damage PROPERTIES LABELS cli TIMEOUT ${FLATCUT_TEST_TIMEOUT})

# docs/benchmarks.md's quality tables, of the default strategy and of `auto`, against what this build
# gives (scripts/quality_table.py): the rounds move with the build's arithmetic, so only an optimised
# build is compared, and the 199k-triangle turbine blade is left to the tables' --update.
if(NOT FLATCUT_SANITIZE)
  add_test(NAME quality_table COMMAND ${FLATCUT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/quality_table.py $<TARGET_FILE:flatcut>
           --check ${PROJECT_SOURCE_DIR}/docs/benchmarks.md --max-faces 50000)
  add_test(NAME quality_table_auto COMMAND ${FLATCUT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/quality_table.py $<TARGET_FILE:flatcut>
           --check ${PROJECT_SOURCE_DIR}/docs/benchmarks.md --strategy auto --max-faces 50000)
  set_tests_properties(quality_table quality_table_auto PROPERTIES LABELS cli TIMEOUT ${FLATCUT_TEST_TIMEOUT})
endif()

if(FLATCUT_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(NOT FLATCUT_SERVICE)
  return()
endif()

# The service: request parsing, the protobuf codec, the job store, and the real flatcutd over loopback.
foreach(name array_envelope_test job_request_test result_proto_test file_job_store_test)
  flatcut_test(service ${name} LIBRARIES flatcut_service)
endforeach()
find_package(cpprestsdk REQUIRED)
find_package(OpenSSL REQUIRED)
flatcut_test(service flatcutd_test LIBRARIES flatcut_service cpprestsdk::cpprest OpenSSL::SSL OpenSSL::Crypto)
target_compile_definitions(flatcutd_test PRIVATE FLATCUT_DAEMON="$<TARGET_FILE:flatcutd>")
add_dependencies(flatcutd_test flatcutd)
# The job queue replicas share, on a real redis-server that each test starts.
find_program(FLATCUT_REDIS_SERVER NAMES redis-server PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
flatcut_test(service redis_replicas_test LIBRARIES flatcut_service cpprestsdk::cpprest OpenSSL::SSL OpenSSL::Crypto)
target_compile_definitions(redis_replicas_test PRIVATE FLATCUT_DAEMON="$<TARGET_FILE:flatcutd>" FLATCUT_REDIS_SERVER="${FLATCUT_REDIS_SERVER}")
add_dependencies(redis_replicas_test flatcutd)
flatcut_test(service http_limits_test)
target_compile_definitions(http_limits_test PRIVATE FLATCUT_DAEMON="$<TARGET_FILE:flatcutd>")
add_dependencies(http_limits_test flatcutd)
if(FLATCUT_SANITIZE)
  # cpprestsdk's stream classes are instantiated both in its library (no RTTI merged with ours) and in
  # this test, so UBSan's vptr check reports every call on them as a type mismatch.
  target_compile_options(flatcutd_test PRIVATE -fno-sanitize=vptr)
  target_compile_options(redis_replicas_test PRIVATE -fno-sanitize=vptr)
endif()

# The clients and the curl scripts against a real flatcutd on loopback, and the deployment files.
# Node for the JS client.
find_program(FLATCUT_NODE NAMES node nodejs REQUIRED)
find_program(FLATCUT_NGINX NAMES nginx PATHS /usr/sbin /usr/bin REQUIRED)
# The clients list jobs: keyless, that needs --list-jobs.
set(with_server ${FLATCUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/clients/with_server.py $<TARGET_FILE:flatcutd> --workers 1 --list-jobs 1 --)
add_test(NAME python_client COMMAND ${with_server} ${FLATCUT_PYTHON3} -m unittest -v test_flatcut_client
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/clients/python)
add_test(NAME js_client COMMAND ${with_server} ${FLATCUT_NODE} --test ${PROJECT_SOURCE_DIR}/clients/js/)
# Again as on Debian 12's Node 18, which has no global crypto (this machine's Node may be newer).
add_test(NAME js_client_without_global_crypto COMMAND ${with_server} ${FLATCUT_NODE} --test ${PROJECT_SOURCE_DIR}/clients/js/)
set_tests_properties(js_client_without_global_crypto PROPERTIES
  ENVIRONMENT "NODE_OPTIONS=--import ${CMAKE_CURRENT_SOURCE_DIR}/clients/without_global_crypto.mjs")
add_test(NAME curl_scripts COMMAND ${with_server} ${CMAKE_CURRENT_SOURCE_DIR}/clients/curl_scripts_test.sh)
# The served OpenAPI document against a standard validator (npm's @apidevtools/swagger-parser, pinned by
# its lockfile and installed into the build tree by the fixture).
find_program(FLATCUT_NPM NAMES npm REQUIRED)
set(openapi_check ${CMAKE_CURRENT_BINARY_DIR}/openapi-check)
foreach(file package.json package-lock.json validate_served.mjs)
  configure_file(clients/openapi/${file} ${openapi_check}/${file} COPYONLY)
endforeach()
add_test(NAME openapi_validator_install COMMAND ${FLATCUT_NPM} ci --no-audit --no-fund --loglevel=error WORKING_DIRECTORY ${openapi_check})
set_tests_properties(openapi_validator_install PROPERTIES FIXTURES_SETUP openapi_validator)
add_test(NAME openapi_document COMMAND ${with_server} ${FLATCUT_NODE} ${openapi_check}/validate_served.mjs)
set_tests_properties(openapi_document PROPERTIES FIXTURES_REQUIRED openapi_validator)
set_tests_properties(python_client js_client js_client_without_global_crypto curl_scripts
                     openapi_validator_install openapi_document PROPERTIES LABELS clients TIMEOUT 300)

# The web viewer in a real headless Chromium (Debian's chromium and chromium-driver, driven by
# python3-selenium) against real flatcutd daemons; its model code alone under Node.
find_program(FLATCUT_CHROMIUM NAMES chromium PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
find_program(FLATCUT_CHROMEDRIVER NAMES chromedriver PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME web_viewer COMMAND ${FLATCUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer_test.py $<TARGET_FILE:flatcutd>
         ${FLATCUT_CHROMIUM} ${FLATCUT_CHROMEDRIVER} ${data})
add_test(NAME web_result_model COMMAND ${FLATCUT_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/)
set_tests_properties(web_viewer web_result_model PROPERTIES LABELS web TIMEOUT 300)

add_test(NAME compose_file COMMAND ${FLATCUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/compose_file_test.py $<TARGET_FILE:flatcutd>)
add_test(NAME nginx_proxy COMMAND ${FLATCUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/nginx_proxy_test.py $<TARGET_FILE:flatcutd> ${FLATCUT_NGINX})
set_tests_properties(compose_file nginx_proxy PROPERTIES LABELS deploy TIMEOUT 300)
