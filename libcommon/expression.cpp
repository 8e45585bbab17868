#include "libcommon/expression.hpp"
#include "libcommon/number_text.hpp"

#include <muParser.h>

#include <charconv>
#include <cmath>
#include <numbers>

#include "libcommon/error.hpp"

namespace offsetmesh {


struct Expression::Parser {
  mu::Parser parser;
  double x = 0, y = 0, t = 0;
};

Expression::Expression() : text_("0") {}

Expression::Expression(double constant) : constant_(constant), text_(number_text(constant)) {}

Expression::Expression(const std::string& text, const std::string& where) : text_(text), where_(where) {
  auto p = std::make_unique<Parser>();
  try {
    p->parser.DefineVar("x", &p->x);
    p->parser.DefineVar("y", &p->y);
    p->parser.DefineVar("t", &p->t);
    p->parser.DefineConst("pi", std::numbers::pi);
    if (text.find_first_not_of(" \t\n") == std::string::npos)
      throw InputError(where + ": empty expression (write a number, or an expression of x, y, t)");
    p->parser.SetExpr(text);
    const auto used = p->parser.GetUsedVar();  // also checks the syntax
    uses_t_ = used.count("t") > 0;
    uses_xy_ = used.count("x") > 0 || used.count("y") > 0;
    if (used.empty()) {
      constant_ = p->parser.Eval();
      if (!std::isfinite(constant_)) throw InputError(where + ": expression \"" + text + "\" is not a finite number");
      return;  // a constant: no parser kept
    }
    p->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(where + ": invalid expression \"" + text + "\": " + e.GetMsg() +
                     " (variables: x, y, t; constants: pi, _e; muparser functions such as sin, exp, sqrt)");
  }
  parser_ = std::move(p);
}

Expression::Expression(const Expression& other)
    : constant_(other.constant_), uses_t_(other.uses_t_), uses_xy_(other.uses_xy_), text_(other.text_), where_(other.where_) {
  if (other.parser_) *this = Expression(other.text_, other.where_);
}

Expression& Expression::operator=(const Expression& other) {
  if (this != &other) {
    Expression copy(other);
    *this = std::move(copy);
  }
  return *this;
}

Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

double Expression::operator()(double x, double y, double t) const {
  if (!parser_) return constant_;
  parser_->x = x;
  parser_->y = y;
  parser_->t = t;
  double v = 0;
  try {
    v = parser_->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(where_ + ": cannot evaluate \"" + text_ + "\": " + e.GetMsg());
  }
  if (!std::isfinite(v))
    throw InputError(where_ + ": expression \"" + text_ + "\" is not finite at x=" + number_text(x) + ", y=" + number_text(y) +
                     ", t=" + number_text(t));
  return v;
}

}  // namespace offsetmesh
