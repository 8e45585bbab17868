// A scalar field of x, y, t: a constant or a muparser expression (system file values, exact
// solutions in tests). Evaluation of a constant costs nothing; an expression is compiled once.
#pragma once

#include <memory>
#include <string>

#include "formats/system_file.hpp"

namespace offsetmesh::fem2d {

class FieldExpression {
 public:
  FieldExpression();                       // the constant 0
  explicit FieldExpression(double constant);
  // Compiles `text`; throws InputError("<where>: ...") when it does not parse or uses a variable
  // other than x, y, t. `where` names the entity for the message ("system.json: boundary group 2: T0").
  FieldExpression(const std::string& text, const std::string& where);
  static FieldExpression from(const ScalarExpr& value, const std::string& where);

  FieldExpression(const FieldExpression& other);
  FieldExpression& operator=(const FieldExpression& other);
  FieldExpression(FieldExpression&&) noexcept;
  FieldExpression& operator=(FieldExpression&&) noexcept;
  ~FieldExpression();

  double operator()(double x, double y, double t = 0) const;
  bool is_constant() const { return !parser_; }
  bool depends_on_time() const { return uses_t_; }
  double constant() const { return constant_; }  // meaningful when is_constant()
  const std::string& text() const { return text_; }

 private:
  struct Parser;
  std::unique_ptr<Parser> parser_;
  double constant_ = 0;
  bool uses_t_ = false;
  std::string text_;
  std::string where_;
};

}  // namespace offsetmesh::fem2d
