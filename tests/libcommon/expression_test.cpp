// The shared expression type (libcommon/expression.hpp): constants folded, x/y/t and pi, messages
// naming the entity, the expression and muparser's complaint; copies evaluate independently.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "libcommon/error.hpp"
#include "libcommon/expression.hpp"

namespace offsetmesh::test {
namespace {

std::string message_of(const std::string& text) {
  try {
    Expression e(text, "system.json: boundary_conditions[2].value");
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST(Expression, ConstantsFoldAndVariablesEvaluate) {
  const Expression c("2*pi", "w");
  EXPECT_TRUE(c.is_constant());
  EXPECT_EQ(c.constant(), 2 * std::numbers::pi);
  const Expression f("x^2 + sin(y) * exp(-t)", "w");
  EXPECT_FALSE(f.is_constant());
  EXPECT_TRUE(f.depends_on_time());
  EXPECT_TRUE(f.depends_on_space());
  EXPECT_DOUBLE_EQ(f(3, 0.5, 1), 9 + std::sin(0.5) * std::exp(-1.0));
  const Expression copy = f;  // its own parser and variables
  EXPECT_DOUBLE_EQ(copy(1, 0, 0), 1.0);
  EXPECT_DOUBLE_EQ(f(2, 0, 0), 4.0);
  EXPECT_EQ(Expression(0.1).constant(), 0.1);
  EXPECT_EQ(Expression(0.1).text(), "0.1");
  EXPECT_FALSE(Expression("_pi * x", "w").is_constant());
}

TEST(Expression, MessagesNameEntityExpressionAndProblem) {
  const std::string bad_var = message_of("x + z");
  EXPECT_EQ(bad_var.rfind("system.json: boundary_conditions[2].value: invalid expression \"x + z\": ", 0), 0u) << bad_var;
  EXPECT_NE(bad_var.find("z"), std::string::npos);
  EXPECT_NE(message_of("sin(x").find("invalid expression \"sin(x\""), std::string::npos);
  EXPECT_NE(message_of("").find("empty expression"), std::string::npos);
  EXPECT_NE(message_of("1/0").find("is not a finite number"), std::string::npos);
  const Expression f("1/x", "problem.json: materials[0].k");
  try {
    f(0, 1, 0);
    ADD_FAILURE() << "no error at x = 0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("problem.json: materials[0].k: expression \"1/x\" is not finite at x=0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace offsetmesh::test
