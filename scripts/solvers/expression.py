"""The system file's muparser expressions (formats/system.md, "Scalars and expressions") in Python:
parsed once into a small tree, evaluated at points, or written as FreeFem++ text.

    e = expression.parse("37 + 2*sin(_pi*x)*exp(-t)", "system.json: sources[0].strength")
    e.eval(0.5, 0.25, 0.0)      # a float
    e.freefem(t=0.0)            # fully parenthesised FreeFem++ text of x, y

The grammar is muparser 2.3's (the version the tools link): `?:` lowest, then `||`, `&&`,
comparisons, `+ -`, `* /`, unary minus, `^` (right-associative, so -2^2 = -4); variables x, y, t;
constants pi, _pi, _e; muparser's built-in functions. Comparisons and logic give 1 or 0.
Python 3 standard library only.
"""
import math
import re

FUNCTIONS = {
    "sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin, "acos": math.acos, "atan": math.atan,
    "sinh": math.sinh, "cosh": math.cosh, "tanh": math.tanh, "asinh": math.asinh, "acosh": math.acosh,
    "atanh": math.atanh, "log2": math.log2, "log10": math.log10, "log": math.log, "ln": math.log, "exp": math.exp,
    "sqrt": math.sqrt, "abs": abs, "rint": lambda v: float(round(v)),
    "sign": lambda v: float((v > 0) - (v < 0)), "atan2": math.atan2,
    "min": min, "max": max, "sum": lambda *a: math.fsum(a), "avg": lambda *a: math.fsum(a) / len(a),
}
ARITY = {"atan2": 2}
VARIADIC = {"min", "max", "sum", "avg"}
CONSTANTS = {"pi": math.pi, "_pi": math.pi, "_e": math.e}
TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)|([A-Za-z_]\w*)|"
                   r"(\|\||&&|<=|>=|==|!=|[-+*/^(),<>?:]))")
COMPARISONS = ("<=", ">=", "==", "!=", "<", ">")


class ExpressionError(ValueError):
    pass


class Expression:
    def __init__(self, tree, text):
        self.tree = tree
        self.text = text

    def is_constant(self):
        return self.tree[0] == "num"

    def uses(self, name):
        return _uses(self.tree, name)

    def eval(self, x, y, t=0.0):
        return float(_eval(self.tree, {"x": x, "y": y, "t": t}))

    def freefem(self, t=0.0):
        return _freefem(self.tree, t)


def parse(value, where):
    """A system value (JSON number or muparser string) as an Expression; ExpressionError names WHERE."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ExpressionError(f"{where}: expected a number or an expression, got {value!r}")
    if not isinstance(value, str):
        if not math.isfinite(value):
            raise ExpressionError(f"{where}: value {value!r} is not finite")
        return Expression(("num", float(value)), repr(value))
    tokens, pos = [], 0
    text = value.rstrip()
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise ExpressionError(f"{where}: invalid expression \"{value}\": unexpected character at {pos}")
        tokens.append(m.group(1) or m.group(2) or m.group(3))
        pos = m.end()
    if not tokens:
        raise ExpressionError(f"{where}: empty expression")
    parser = _Parser(tokens, value, where)
    tree = parser.ternary()
    if parser.i != len(tokens):
        parser.fail(f"unexpected '{tokens[parser.i]}'")
    return Expression(tree, value)


class _Parser:
    def __init__(self, tokens, text, where):
        self.tokens, self.text, self.where, self.i = tokens, text, where, 0

    def fail(self, why):
        raise ExpressionError(f"{self.where}: invalid expression \"{self.text}\": {why}")

    def peek(self):
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self, expected=None):
        tok = self.peek()
        if tok is None or (expected is not None and tok != expected):
            self.fail(f"expected '{expected}'" if expected else "unexpected end")
        self.i += 1
        return tok

    def ternary(self):
        c = self.binary(0)
        if self.peek() == "?":
            self.take()
            a = self.ternary()
            self.take(":")
            return ("if", c, a, self.ternary())
        return c

    LEVELS = [("||",), ("&&",), COMPARISONS, ("+", "-"), ("*", "/")]

    def binary(self, level):
        if level == len(self.LEVELS):
            return self.unary()
        left = self.binary(level + 1)
        while self.peek() in self.LEVELS[level]:
            op = self.take()
            left = ("op", op, left, self.binary(level + 1))
        return left

    def unary(self):
        if self.peek() in ("-", "+"):
            sign = self.take()
            operand = self.unary()
            return ("neg", operand) if sign == "-" else operand
        return self.power()

    def power(self):
        base = self.atom()
        if self.peek() == "^":
            self.take()
            return ("op", "^", base, self.unary())  # right-associative, 2^-1 allowed
        return base

    def atom(self):
        tok = self.take()
        if tok == "(":
            e = self.ternary()
            self.take(")")
            return e
        if tok[0].isdigit() or tok[0] == ".":
            return ("num", float(tok))
        if tok in ("x", "y", "t"):
            return ("var", tok)
        if tok in CONSTANTS:
            return ("num", CONSTANTS[tok])
        if tok in FUNCTIONS:
            self.take("(")
            args = [self.ternary()]
            while self.peek() == ",":
                self.take()
                args.append(self.ternary())
            self.take(")")
            want = ARITY.get(tok, 1)
            if (tok in VARIADIC and not args) or (tok not in VARIADIC and len(args) != want):
                self.fail(f"{tok} takes {want} argument(s), got {len(args)}")
            return ("call", tok, args)
        self.fail(f"unknown name '{tok}' (variables: x, y, t; constants: pi, _pi, _e)")


def _uses(tree, name):
    kind = tree[0]
    if kind == "var":
        return tree[1] == name
    if kind == "num":
        return False
    if kind == "call":
        return any(_uses(a, name) for a in tree[2])
    return any(_uses(a, name) for a in tree[1:] if isinstance(a, tuple))


def _eval(tree, env):
    kind = tree[0]
    if kind == "num":
        return tree[1]
    if kind == "var":
        return env[tree[1]]
    if kind == "neg":
        return -_eval(tree[1], env)
    if kind == "if":
        return _eval(tree[2], env) if _eval(tree[1], env) != 0 else _eval(tree[3], env)
    if kind == "call":
        return FUNCTIONS[tree[1]](*[_eval(a, env) for a in tree[2]])
    op, a, b = tree[1], _eval(tree[2], env), _eval(tree[3], env)
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    if op == "/":
        return _divide(a, b)
    if op == "^":
        return math.pow(a, b)
    if op == "&&":
        return float(a != 0 and b != 0)
    if op == "||":
        return float(a != 0 or b != 0)
    return float({"<": a < b, ">": a > b, "<=": a <= b, ">=": a >= b, "==": a == b, "!=": a != b}[op])


def _divide(a, b):
    """IEEE division, as muparser's: x/0 is +-inf, 0/0 is nan."""
    if b != 0:
        return a / b
    if a == 0 or math.isnan(a):
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


FREEFEM_NAMES = {"ln": "log", "rint": "rint"}


def _freefem(tree, t):
    kind = tree[0]
    if kind == "num":
        return "(" + repr(tree[1]) + ")"
    if kind == "var":
        return "(" + repr(float(t)) + ")" if tree[1] == "t" else tree[1]
    if kind == "neg":
        return "(-" + _freefem(tree[1], t) + ")"
    if kind == "if":
        return f"(({_freefem(tree[1], t)} != 0.) ? {_freefem(tree[2], t)} : {_freefem(tree[3], t)})"
    if kind == "call":
        name, args = tree[1], [_freefem(a, t) for a in tree[2]]
        if name == "log2":
            return f"(log({args[0]})/log(2.))"
        if name == "sign":
            return f"(({args[0]} > 0.) ? 1. : (({args[0]} < 0.) ? -1. : 0.))"
        if name in ("min", "max"):
            text = args[0]
            for a in args[1:]:
                text = f"{name}({text}, {a})"
            return "(" + text + ")"
        if name in ("sum", "avg"):
            text = "(" + " + ".join(args) + ")"
            return f"({text}/{float(len(args))!r})" if name == "avg" else text
        return f"{FREEFEM_NAMES.get(name, name)}({', '.join(args)})"
    op, a, b = tree[1], _freefem(tree[2], t), _freefem(tree[3], t)
    if op in ("+", "-", "*", "/", "^"):
        return f"({a}{op}{b})"
    if op in ("&&", "||"):
        return f"((({a} != 0.) {op} ({b} != 0.)) ? 1. : 0.)"
    return f"(({a} {op} {b}) ? 1. : 0.)"
