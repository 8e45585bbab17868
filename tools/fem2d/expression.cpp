#include "tools/fem2d/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <sstream>

#include "libcommon/error.hpp"

namespace offsetmesh::fem2d {

struct FieldExpression::Parser {
  mu::Parser parser;
  double x = 0, y = 0, t = 0;
};

FieldExpression::FieldExpression() : text_("0") {}

FieldExpression::FieldExpression(double constant) : constant_(constant) {
  std::ostringstream s;
  s.precision(17);
  s << constant;
  text_ = s.str();
}

FieldExpression::FieldExpression(const std::string& text, const std::string& where) : text_(text), where_(where) {
  auto p = std::make_unique<Parser>();
  try {
    p->parser.DefineVar("x", &p->x);
    p->parser.DefineVar("y", &p->y);
    p->parser.DefineVar("t", &p->t);
    p->parser.DefineConst("pi", M_PI);
    p->parser.SetExpr(text);
    const auto used = p->parser.GetUsedVar();  // also checks the syntax
    uses_t_ = used.count("t") > 0;
    if (used.empty()) {
      constant_ = p->parser.Eval();
      if (!std::isfinite(constant_))
        throw InputError(where + ": expression '" + text + "' is not a finite number");
      return;  // a constant: no parser kept
    }
    p->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(where + ": cannot read expression '" + text + "': " + e.GetMsg() +
                     " (use numbers, x, y, t, pi and muparser functions such as sin, exp, sqrt)");
  }
  parser_ = std::move(p);
}

FieldExpression FieldExpression::from(const ScalarExpr& value, const std::string& where) {
  if (value.is_constant) {
    if (!std::isfinite(value.constant)) throw InputError(where + ": value is not a finite number");
    return FieldExpression(value.constant);
  }
  return FieldExpression(value.expr, where);
}

FieldExpression::FieldExpression(const FieldExpression& other)
    : constant_(other.constant_), uses_t_(other.uses_t_), text_(other.text_), where_(other.where_) {
  if (other.parser_) *this = FieldExpression(other.text_, other.where_);
}

FieldExpression& FieldExpression::operator=(const FieldExpression& other) {
  if (this != &other) {
    FieldExpression copy(other);
    *this = std::move(copy);
  }
  return *this;
}

FieldExpression::FieldExpression(FieldExpression&&) noexcept = default;
FieldExpression& FieldExpression::operator=(FieldExpression&&) noexcept = default;
FieldExpression::~FieldExpression() = default;

double FieldExpression::operator()(double x, double y, double t) const {
  if (!parser_) return constant_;
  parser_->x = x;
  parser_->y = y;
  parser_->t = t;
  double v = 0;
  try {
    v = parser_->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(where_ + ": cannot evaluate '" + text_ + "': " + e.GetMsg());
  }
  if (!std::isfinite(v)) {
    std::ostringstream s;
    s << where_ << ": expression '" << text_ << "' is not finite at x=" << x << ", y=" << y << ", t=" << t;
    throw InputError(s.str());
  }
  return v;
}

}  // namespace offsetmesh::fem2d
