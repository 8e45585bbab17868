// One scalar expression type for every stage: a constant, or a muparser expression of x, y, t
// (system file values, problem values, exact solutions, size fields). Compiled once, with a
// check that names the file, the entity, the expression and muparser's message; evaluation of a
// constant costs nothing. Variables: x, y, t; constants: pi (and muparser's _pi, _e); functions:
// muparser's (sin, cos, exp, sqrt, atan2, min, max, ...).
// Not thread-safe: evaluation writes the parser's variables; give each thread its own copy.
#pragma once

#include <memory>
#include <string>

namespace offsetmesh {

class Expression {
 public:
  Expression();                       // the constant 0
  explicit Expression(double constant);
  // Compiles `text`; throws InputError("<where>: invalid expression \"<text>\": <muparser's
  // message> (...)") when it does not parse or uses a variable other than x, y, t, and
  // InputError("<where>: expression \"<text>\" is not a finite number") for a constant such as
  // 1/0. `where` names the file and entity ("system.json: boundary_conditions[2].value").
  Expression(const std::string& text, const std::string& where);

  Expression(const Expression& other);
  Expression& operator=(const Expression& other);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  // The value at (x, y, t); throws InputError naming `where` and the point when it is not finite.
  double operator()(double x, double y, double t = 0) const;
  bool is_constant() const { return !parser_; }  // no variable used: evaluated once
  bool depends_on_time() const { return uses_t_; }
  bool depends_on_space() const { return uses_xy_; }
  double constant() const { return constant_; }  // meaningful when is_constant()
  const std::string& text() const { return text_; }
  const std::string& where() const { return where_; }

 private:
  struct Parser;
  std::unique_ptr<Parser> parser_;
  double constant_ = 0;
  bool uses_t_ = false;
  bool uses_xy_ = false;
  std::string text_;
  std::string where_;
};

}  // namespace offsetmesh
