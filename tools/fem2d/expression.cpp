#include "tools/fem2d/expression.hpp"

#include <cmath>

#include "libcommon/error.hpp"

namespace offsetmesh::fem2d {

FieldExpression FieldExpression::from(const ScalarExpr& value, const std::string& where) {
  if (value.is_constant) {
    if (!std::isfinite(value.constant)) throw InputError(where + ": value is not a finite number");
    return FieldExpression(value.constant);
  }
  return FieldExpression(value.expr, where);
}

}  // namespace offsetmesh::fem2d
