#include "libcommon/coordinate_range.hpp"

#include <cmath>
#include <cstdio>

#include "libcommon/error.hpp"

namespace offsetmesh {

void check_coordinate_range(const std::string& file, const std::vector<Vec2>& points, const std::optional<BoundingBox>& domain,
                            const std::function<std::string(std::size_t)>& point_name) {
  auto text = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  const std::string rescale = ": rescale the problem (its units) into that range";
  double largest = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 p = points[i];
    const double m = std::fmax(std::fabs(p.x), std::fabs(p.y));
    largest = std::fmax(largest, m);
    if (!(m <= max_coordinate_magnitude))
      throw InputError(file + ": " + point_name(i) + ": the point (" + text(p.x) + ", " + text(p.y) + ") lies beyond |x|, |y| <= " +
                       text(max_coordinate_magnitude) + ", the coordinate range offsetmesh computes in" + rescale);
  }
  if (!domain) return;
  const BoundingBox& box = *domain;
  const double extent = box.largest_extent();
  for (const Vec2 c : {box.min, box.max}) largest = std::fmax(largest, std::fmax(std::fabs(c.x), std::fabs(c.y)));
  if (!(largest <= max_coordinate_magnitude))
    throw InputError(file + ": the domain reaches (" + text(box.max.x) + ", " + text(box.max.y) + "), beyond |x|, |y| <= " +
                     text(max_coordinate_magnitude) + ", the coordinate range offsetmesh computes in" + rescale);
  if (!(extent >= min_domain_extent) || !(extent >= min_relative_extent * largest))
    throw InputError(file + ": the domain's extent " + text(extent) + " (from (" + text(box.min.x) + ", " + text(box.min.y) +
                     ") to (" + text(box.max.x) + ", " + text(box.max.y) + ")) is below " +
                     (extent < min_domain_extent ? text(min_domain_extent)
                                                 : text(min_relative_extent) + " times its largest coordinate " + text(largest)) +
                     ": the points' digits would be lost" + rescale);
}

}  // namespace offsetmesh
