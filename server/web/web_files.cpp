#include "server/web/web_files.h"

#include <openssl/sha.h>

#include <map>

namespace flatcut::web {
namespace {

std::string_view content_type_of(std::string_view path) {
  static const std::map<std::string_view, std::string_view> types = {
      {".html", "text/html; charset=utf-8"},   {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},     {".svg", "image/svg+xml"},
      {".png", "image/png"},                   {".txt", "text/plain; charset=utf-8"},
      {".LICENSE", "text/plain; charset=utf-8"}};
  const auto dot = path.rfind('.');
  const auto found = dot == std::string_view::npos ? types.end() : types.find(path.substr(dot));
  return found == types.end() ? "application/octet-stream" : found->second;
}

std::string etag_of(std::string_view bytes) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest);
  static const char hex[] = "0123456789abcdef";
  std::string tag = "\"";
  for (int i = 0; i < 8; ++i) tag += {hex[digest[i] >> 4], hex[digest[i] & 15]};
  return tag + "\"";
}

}  // namespace

const WebFile* find_web_file(std::string_view path) {
  static const std::map<std::string_view, WebFile> served = [] {
    std::map<std::string_view, WebFile> files;
    for (const EmbeddedFile& file : embedded_files()) files[file.path] = {file.bytes, content_type_of(file.path), etag_of(file.bytes)};
    return files;
  }();
  const auto found = served.find(path == "/" ? std::string_view("/app/index.html") : path);
  return found == served.end() ? nullptr : &found->second;
}

}  // namespace flatcut::web
