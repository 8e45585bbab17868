// Joining two stage files by name: materials and boundary groups carry an id (what per-triangle
// and per-edge arrays use) and a name (what the user wrote). Every stage that reads two files
// checks that the two agree before it uses the ids. Rule: formats/README.md, "Names and ids".
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"

namespace offsetmesh {

struct NamedId {
  int id = 0;
  std::string name;
};

std::vector<NamedId> named_ids(const std::vector<MaterialRef>& refs);
std::vector<NamedId> named_ids(const std::vector<BoundaryGroup>& groups);

// Throws InputError when an entry of `a` and an entry of `b` share an id but not the name, or a
// name but not the id (empty names are not compared: such an entry is joined by id alone). The
// message names `what` ("material", "boundary group"), the entity and both files, and ends with
// `remedy` when it is not empty. Entries present in only one of the lists are not errors here.
void check_names_agree(const std::string& what, const std::string& file_a, const std::vector<NamedId>& a,
                       const std::string& file_b, const std::vector<NamedId>& b, const std::string& remedy = "");

}  // namespace offsetmesh
