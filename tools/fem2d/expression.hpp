// A scalar field of x, y, t for fem2d: the shared expression type (libcommon/expression.hpp), plus
// the conversion from a system file value (a constant or an expression string).
#pragma once

#include <string>

#include "formats/system_file.hpp"
#include "libcommon/expression.hpp"

namespace offsetmesh::fem2d {

class FieldExpression : public Expression {
 public:
  using Expression::Expression;
  FieldExpression() = default;
  FieldExpression(Expression e) : Expression(std::move(e)) {}  // NOLINT: implicit on purpose
  // A constant (finite, else InputError naming `where`) or the compiled expression.
  static FieldExpression from(const ScalarExpr& value, const std::string& where);
};

}  // namespace offsetmesh::fem2d
