find_package(nlohmann_json 3.11 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Beast and Asio, header-only: the HTTP layer
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of the job store's entries
find_package(Hiredis REQUIRED)  # the job queue on Redis that replicas share

# The protobuf schema (proto/flatcut.proto), compiled.
protobuf_generate_cpp(FLATCUT_PROTO_SOURCES FLATCUT_PROTO_HEADERS ${PROJECT_SOURCE_DIR}/proto/flatcut.proto)
add_library(flatcut_proto ${FLATCUT_PROTO_SOURCES})
target_include_directories(flatcut_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(flatcut_proto PUBLIC protobuf::libprotobuf)

# The protobuf forms of a job request and of the result document; only the service links them.
add_library(flatcut_protobuf_codec proto/job_request_proto.cpp proto/result_proto.cpp)
target_link_libraries(flatcut_protobuf_codec PUBLIC flatcut_core flatcut_proto nlohmann_json::nlohmann_json PRIVATE flatcut_warnings)

# The OpenAPI document, compiled in; editing openapi.json reconfigures.
file(READ api/openapi.json FLATCUT_OPENAPI)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS api/openapi.json)
configure_file(api/openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)

# The web viewer's files, compiled in (server/web/web_files.h); the JS client is served from its own
# folder, so that the page runs the very client that clients/js ships.
set(web_sources
  /app/index.html=${CMAKE_CURRENT_SOURCE_DIR}/web/index.html
  /app/app.css=${CMAKE_CURRENT_SOURCE_DIR}/web/app.css
  /app/app.js=${CMAKE_CURRENT_SOURCE_DIR}/web/app.js
  /app/model_view.js=${CMAKE_CURRENT_SOURCE_DIR}/web/model_view.js
  /app/pattern_view.js=${CMAKE_CURRENT_SOURCE_DIR}/web/pattern_view.js
  /app/result_model.js=${CMAKE_CURRENT_SOURCE_DIR}/web/result_model.js
  /app/flatcut.js=${PROJECT_SOURCE_DIR}/clients/js/flatcut.js
  /app/vendor/three.module.min.js=${CMAKE_CURRENT_SOURCE_DIR}/web/vendor/three.module.min.js
  /app/vendor/three.LICENSE=${CMAKE_CURRENT_SOURCE_DIR}/web/vendor/three.LICENSE)
set(web_files "")
foreach(pair IN LISTS web_sources)
  string(REGEX REPLACE "^[^=]*=" "" file "${pair}")
  list(APPEND web_files "${file}")
endforeach()
string(REPLACE ";" "\\;" web_sources_argument "${web_sources}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_web_files.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_web_files.cpp -DHEADER=server/web/web_files.h
          -DNAMESPACE=flatcut::web "-DFILES=${web_sources_argument}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${web_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the web viewer's files")

# Everything of the service but main(): the integration tests and flatcutd share it.
add_library(flatcut_service
  api/api.cpp
  api/array_envelope.cpp
  api/base64.cpp
  api/job_request.cpp
  api/problem.cpp
  api/result_files.cpp
  api/strict_json.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp
  http/beast_listener.cpp
  http/http_message.cpp
  jobs/file_job_store.cpp
  jobs/job.cpp
  jobs/job_attempt.cpp
  jobs/job_service.cpp
  jobs/json_log.cpp
  jobs/redis_client.cpp
  jobs/redis_job_queue.cpp
  web/web_files.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_web_files.cpp)
target_link_libraries(flatcut_service
  PUBLIC flatcut_core flatcut_document flatcut_protobuf_codec nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE Boost::headers OpenSSL::Crypto ZLIB::ZLIB Hiredis::Hiredis flatcut_warnings)

add_executable(flatcutd daemon/main.cpp)
target_link_libraries(flatcutd PRIVATE flatcut_service flatcut_warnings)
