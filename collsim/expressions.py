"""The arithmetic of derived sweep keys (``[sweep.derived]``, docs/formats.md): a small grammar of our
own, parsed by recursive descent into a tree and evaluated on NumPy arrays — user text is never
handed to Python's ``eval``, and nothing but the operations below can run.

Grammar::

    expression := term (("+" | "-") term)*
    term       := unary (("*" | "/") unary)*
    unary      := ("+" | "-") unary | power
    power      := atom (("^" | "**") unary)?          (right-associative: 2^3^2 = 2^9)
    atom       := number | name | function "(" expression ("," expression)* ")" | "(" expression ")"
    number     := 12, 0.5, 1e-3, 2.5E+4
    name       := a dotted scenario key: striking.length, striking.tanks.0.filling, striking.gyradius.2
    function   := sqrt exp log log10 abs sin cos tan (radians) min max (two or more) floor ceil
                  clip (x, low, high); constants: pi

An expression's names are other keys of the sweep: swept parameters, other derived keys, or values
of the base scenario.  :func:`parse` raises :class:`ExpressionError` with the position of what it
does not understand.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

#: longest expression text accepted, and deepest nesting (a recursion bound, not a taste)
MAX_LENGTH = 2000
MAX_DEPTH = 60

FUNCTIONS = {
    "sqrt": (1, np.sqrt), "exp": (1, np.exp), "log": (1, np.log), "log10": (1, np.log10), "abs": (1, np.abs),
    "sin": (1, np.sin), "cos": (1, np.cos), "tan": (1, np.tan), "floor": (1, np.floor), "ceil": (1, np.ceil),
    "min": (-2, np.minimum), "max": (-2, np.maximum), "clip": (3, np.clip),
}
CONSTANTS = {"pi": math.pi}

_TOKEN = re.compile(r"""\s*(?:
    (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)*)
  | (?P<op>\*\*|[-+*/^(),])
)""", re.VERBOSE)


class ExpressionError(ValueError):
    """An expression that does not parse: ``message`` and the 0-based ``position`` in the text."""

    def __init__(self, message: str, position: int):
        super().__init__(f"{message} at character {position + 1}")
        self.message = message
        self.position = position


@dataclass(frozen=True)
class Expression:
    """A parsed expression: its text, its tree and the names it reads."""

    text: str
    tree: tuple
    names: frozenset

    def evaluate(self, values: dict) -> np.ndarray:
        """The expression on arrays (or numbers) of the names it reads; IEEE arithmetic (a division by
        zero gives inf, the log of a negative number NaN — the case's validation then refuses it)."""
        with np.errstate(all="ignore"):
            return np.asarray(_eval(self.tree, values), dtype=float)


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out, pos = [], 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            at = pos + len(text[pos:]) - len(text[pos:].lstrip())
            raise ExpressionError(f"unexpected {text[at]!r}", at)
        kind = m.lastgroup
        out.append((kind, m.group(kind), m.start(kind)))
        pos = m.end()
    out.append(("end", "", len(text)))
    return out


class _Parser:
    def __init__(self, text: str):
        self.toks = _tokens(text)
        self.i = 0
        self.depth = 0
        self.names: set[str] = set()

    def peek(self):
        return self.toks[self.i]

    def take(self, value: str | None = None):
        tok = self.toks[self.i]
        if value is not None and tok[1] != value:
            what = "the end" if tok[0] == "end" else repr(tok[1])
            raise ExpressionError(f"expected {value!r}, found {what}", tok[2])
        self.i += 1
        return tok

    def nest(self):
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ExpressionError(f"nested deeper than {MAX_DEPTH} levels", self.peek()[2])

    def expression(self):
        self.nest()
        node = self.term()
        while self.peek()[1] in ("+", "-"):
            op = self.take()[1]
            node = (op, node, self.term())
        self.depth -= 1
        return node

    def term(self):
        node = self.unary()
        while self.peek()[1] in ("*", "/"):
            op = self.take()[1]
            node = (op, node, self.unary())
        return node

    def unary(self):
        if self.peek()[1] in ("+", "-"):
            self.nest()
            op = self.take()[1]
            node = self.unary()
            self.depth -= 1
            return node if op == "+" else ("neg", node)
        return self.power()

    def power(self):
        node = self.atom()
        if self.peek()[1] in ("^", "**"):
            self.take()
            self.nest()
            node = ("^", node, self.unary())
            self.depth -= 1
        return node

    def atom(self):
        kind, value, pos = self.peek()
        if kind == "number":
            self.take()
            return ("num", float(value))
        if kind == "name":
            self.take()
            if self.peek()[1] == "(":
                return self.call(value, pos)
            if value in CONSTANTS:
                return ("num", CONSTANTS[value])
            if value in FUNCTIONS:
                raise ExpressionError(f"function {value} needs its arguments in parentheses", pos)
            self.names.add(value)
            return ("name", value)
        if value == "(":
            self.take()
            node = self.expression()
            self.take(")")
            return node
        what = "the end of the expression" if kind == "end" else repr(value)
        raise ExpressionError(f"expected a number, a key or '(', found {what}", pos)

    def call(self, name: str, pos: int):
        if name not in FUNCTIONS:
            raise ExpressionError(f"unknown function {name!r} (known: {', '.join(sorted(FUNCTIONS))})", pos)
        arity, _ = FUNCTIONS[name]
        self.take("(")
        args = [self.expression()]
        while self.peek()[1] == ",":
            self.take()
            args.append(self.expression())
        self.take(")")
        if (arity > 0 and len(args) != arity) or (arity < 0 and len(args) < -arity):
            want = f"{arity}" if arity > 0 else f"at least {-arity}"
            raise ExpressionError(f"{name} takes {want} argument{'s' if abs(arity) > 1 else ''}, not {len(args)}", pos)
        return ("call", name, tuple(args))


def parse(text: str) -> Expression:
    """Parse an expression (see the module's grammar)."""
    if not isinstance(text, str):
        raise ExpressionError("an expression is a string", 0)
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"longer than {MAX_LENGTH} characters", MAX_LENGTH)
    if not text.strip():
        raise ExpressionError("empty expression", 0)
    p = _Parser(text)
    tree = p.expression()
    kind, value, pos = p.peek()
    if kind != "end":
        raise ExpressionError(f"unexpected {value!r} after a complete expression", pos)
    return Expression(text, tree, frozenset(p.names))


def _eval(node, values):
    op = node[0]
    if op == "num":
        return node[1]
    if op == "name":
        return values[node[1]]
    if op == "neg":
        return -_eval(node[1], values)
    if op == "call":
        fn = FUNCTIONS[node[1]][1]
        args = [_eval(a, values) for a in node[2]]
        if node[1] in ("min", "max"):
            out = args[0]
            for a in args[1:]:
                out = fn(out, a)
            return out
        return fn(*args)
    a, b = _eval(node[1], values), _eval(node[2], values)
    if op == "+":
        return np.add(a, b)
    if op == "-":
        return np.subtract(a, b)
    if op == "*":
        return np.multiply(a, b)
    if op == "/":
        return np.divide(a, b)
    return np.power(np.asarray(a, dtype=float), b)


def evaluation_order(deps: dict[str, frozenset]) -> list[str]:
    """The derived keys in an order in which each comes after the derived keys it reads; raises
    ValueError naming a cycle (``a → b → a``)."""
    order: list[str] = []
    state: dict[str, int] = {}          # 1 visiting, 2 done

    def visit(k, path):
        if state.get(k) == 2:
            return
        if state.get(k) == 1:
            cyc = path[path.index(k):] + [k]
            raise ValueError(" → ".join(cyc))
        state[k] = 1
        for d in sorted(deps[k]):
            if d in deps:
                visit(d, path + [k])
        state[k] = 2
        order.append(k)

    for k in deps:
        visit(k, [])
    return order
