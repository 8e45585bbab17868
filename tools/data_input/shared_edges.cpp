#include "tools/data_input/shared_edges.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <unordered_map>

#include "libcommon/log.hpp"

namespace offsetmesh::data_input {

namespace {
std::string number_text(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}
std::string point_text(Vec2 p) { return "(" + number_text(p.x) + ", " + number_text(p.y) + ")"; }
}  // namespace

int merge_shared_edges(BoundaryModel& model) {
  const std::size_t n = model.pieces.size();
  std::unordered_map<std::uint64_t, int> first_of;  // unordered vertex pair -> kept piece
  std::vector<int> new_index(n, -1);
  std::vector<bool> flip(n, false);
  std::vector<Piece> kept;
  kept.reserve(n);
  int dropped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Piece& p = model.pieces[i];
    if (p.start != p.end && p.curve->is_straight()) {
      const auto lo = static_cast<std::uint64_t>(std::min(p.start, p.end));
      const auto hi = static_cast<std::uint64_t>(std::max(p.start, p.end));
      const auto [it, inserted] = first_of.try_emplace((lo << 32) | hi, static_cast<int>(kept.size()));
      if (!inserted) {
        const Piece& k = kept[it->second];
        new_index[i] = it->second;
        flip[i] = k.start != p.start;
        ++dropped;
        log_verbose(model.source + ": " + model.entities[p.entity] + " and " + model.entities[k.entity] +
                    " share the edge " + point_text(model.vertices[p.start]) + " - " + point_text(model.vertices[p.end]) +
                    "; meshed once, the interface between their regions");
        continue;
      }
    }
    new_index[i] = static_cast<int>(kept.size());
    kept.push_back(p);
  }
  if (dropped == 0) return 0;
  model.pieces.swap(kept);
  for (LoopRef& loop : model.loops)
    for (std::size_t k = 0; k < loop.pieces.size(); ++k) {
      const int old = loop.pieces[k];
      loop.pieces[k] = new_index[old];
      if (flip[old]) loop.reversed[k] = !loop.reversed[k];
    }
  return dropped;
}

}  // namespace offsetmesh::data_input
