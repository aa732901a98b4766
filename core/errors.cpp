#include "core/errors.h"

namespace flatcut {

std::string describe(const Location& where) {
  std::string out;
  auto append = [&out](const std::string& part) {
    if (!out.empty()) out += ", ";
    out += part;
  };
  if (where.face) append("face " + std::to_string(*where.face));
  if (where.vertex) append("vertex " + std::to_string(*where.vertex));
  if (where.line) append("line " + std::to_string(*where.line));
  if (where.byte_offset && !where.line) append("byte " + std::to_string(*where.byte_offset));
  return out;
}

}  // namespace flatcut
