#include "tools/assess/density_transfer.hpp"

#include <string>

#include "libcommon/error.hpp"
#include "libcommon/size_field.hpp"

namespace offsetmesh::assess {

std::vector<double> transfer_density(const DensityField& previous, const std::vector<Vec2>& points) {
  require(previous.h.size() == previous.nodes.size(),
          "density transfer: the previous density has " + std::to_string(previous.h.size()) + " sizes for " +
              std::to_string(previous.nodes.size()) + " nodes");
  require(!previous.triangles.empty(), "density transfer: the previous density has no triangles");
  const TriangleLocator locator(previous.nodes, previous.triangles);
  std::vector<double> values(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) values[i] = interpolate(locator, locator.locate(points[i]), previous.h);
  return values;
}

}  // namespace offsetmesh::assess
