#include "formats/name_check.hpp"

#include <map>

#include "libcommon/error.hpp"

namespace offsetmesh {

std::vector<NamedId> named_ids(const std::vector<MaterialRef>& refs) {
  std::vector<NamedId> out;
  out.reserve(refs.size());
  for (const MaterialRef& r : refs) out.push_back({r.id, r.name});
  return out;
}

std::vector<NamedId> named_ids(const std::vector<BoundaryGroup>& groups) {
  std::vector<NamedId> out;
  out.reserve(groups.size());
  for (const BoundaryGroup& g : groups) out.push_back({g.id, g.name});
  return out;
}

void check_names_agree(const std::string& what, const std::string& file_a, const std::vector<NamedId>& a,
                       const std::string& file_b, const std::vector<NamedId>& b, const std::string& remedy) {
  std::map<int, std::string> name_of_id;
  std::map<std::string, int> id_of_name;
  for (const NamedId& e : b) {
    name_of_id.emplace(e.id, e.name);
    if (!e.name.empty()) id_of_name.emplace(e.name, e.id);
  }
  const std::string tail = remedy.empty() ? std::string() : "; " + remedy;
  for (const NamedId& e : a) {
    if (e.name.empty()) continue;
    if (auto it = name_of_id.find(e.id); it != name_of_id.end() && !it->second.empty() && it->second != e.name)
      throw InputError(file_a + " and " + file_b + " disagree on " + what + " " + std::to_string(e.id) + ": it is '" +
                       e.name + "' in " + file_a + " but '" + it->second + "' in " + file_b +
                       " (the two files number their " + what + "s differently)" + tail);
    if (auto it = id_of_name.find(e.name); it != id_of_name.end() && it->second != e.id)
      throw InputError(file_a + " and " + file_b + " disagree on " + what + " '" + e.name + "': its id is " +
                       std::to_string(e.id) + " in " + file_a + " but " + std::to_string(it->second) + " in " + file_b +
                       " (the two files number their " + what + "s differently)" + tail);
  }
}

}  // namespace offsetmesh
