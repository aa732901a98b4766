// The web viewer's files (server/web/), compiled into flatcutd so that it serves them from any folder
// and offline: GET / is index.html, GET /app/NAME the rest.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace flatcut::web {

struct EmbeddedFile {
  std::string_view path;   // as served: "/app/app.js"
  std::string_view bytes;
};
// Every file, generated from server/web/ by cmake/EmbedFiles.cmake.
std::span<const EmbeddedFile> embedded_files();

struct WebFile {
  std::string_view bytes;
  std::string_view content_type;  // from the name's extension
  std::string etag;               // a quoted hash of the bytes, for If-None-Match
};
// The file served at `path` ("/" is /app/index.html); nullptr if there is none.
const WebFile* find_web_file(std::string_view path);

}  // namespace flatcut::web
