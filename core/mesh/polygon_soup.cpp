#include "core/mesh/polygon_soup.h"

namespace flatcut {

const char* to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return "obj";
    case MeshFormat::off: return "off";
    case MeshFormat::ply: return "ply";
    case MeshFormat::stl: return "stl";
    case MeshFormat::arrays: return "arrays";
  }
  return "unknown";
}

PolygonSoup soup_from_arrays(std::span<const Vec3> vertices,
                             std::span<const std::vector<std::int64_t>> faces) {
  PolygonSoup soup;
  soup.positions.assign(vertices.begin(), vertices.end());
  soup.polygon_offsets.reserve(faces.size() + 1);
  for (const auto& face : faces) {
    soup.polygon_vertices.insert(soup.polygon_vertices.end(), face.begin(), face.end());
    soup.close_polygon();
  }
  return soup;
}

}  // namespace flatcut
