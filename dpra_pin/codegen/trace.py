"""A function namespace whose values are C expressions: the formulas traced into C.

The formulas of :mod:`dpra_pin.kinematics` and :mod:`dpra_pin.jacobians` are written once
over a function namespace ``xp`` (:mod:`dpra_pin.kinematics.xp`). A :class:`Tracer` is a
third one, with the same names (``sin``, ``cos``, ``sqrt``, ``atan2``, ``asin``,
``acos``, ``hypot``, ``isfinite``, ``clip``, ``maximum``, ``minimum``, ``where``,
``reciprocal``, ``absmax``); its values are :class:`Expr` nodes of one expression graph.
Running a formula on them records every operation the floats would do, in the same order;
:class:`CFunction` then writes the operations one of its outputs needs as straight-line C:
one statement per shared value (common subexpressions are merged as they are recorded),
single-use arithmetic inlined, fully parenthesised, so that a C99 compiler without
floating-point contraction (``-std=c99``, no ``-ffast-math``) rounds each operation as
Python does. The elementary functions are C's (``<math.h>``) and Python's ``math`` (the same
C library), except ``hypot``, which Python computes itself (both within an ulp).

The namespace keeps the meanings of :mod:`dpra_pin.kinematics.xp_float`: ``maximum(a, b)``
is Python's ``max`` (``a`` unless ``b > a``), ``clip`` keeps NaN, ``reciprocal(x, ok)`` is
``1 / x`` where ``ok`` and NaN elsewhere. A formula that branches on a traced value (``if``
on a comparison, ``float()`` of a value) raises :class:`TracingError`: the control flow of
the kernel is the hand-written template's (:mod:`.template`), not the formulas'.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

__all__ = ["CFunction", "Cut", "Expr", "Tracer", "TracingError", "literal"]

_DOUBLE, _INT = "double", "int"
#: The C name of each elementary function of the namespace.
_CALLS = {
    "sin": "sin",
    "cos": "cos",
    "sqrt": "sqrt",
    "atan2": "atan2",
    "asin": "asin",
    "acos": "acos",
    "hypot": "hypot",
    "fabs": "fabs",
    "pow": "pow",
}
#: Longest expression inlined into its single use (characters).
_INLINE = 72


class TracingError(TypeError):
    """A formula did what a traced value cannot: branch on it, convert it to a Python
    number, or use a value of one generated function in another."""


def literal(value: float) -> str:
    """A C double literal that reads back exactly as ``value`` (shortest repr)."""
    value = float(value)
    if math.isnan(value):
        return "NAN"
    if math.isinf(value):
        return "INFINITY" if value > 0 else "(-INFINITY)"
    text = repr(value)
    return f"({text})" if text.startswith("-") else text


class Expr:
    """One value of the expression graph of a :class:`Tracer` (a node).

    Attributes:
        tracer: The graph it belongs to.
        op: ``"leaf"`` (an input, a named constant or a literal: ``code`` is its C text),
            ``"bin"`` (``args = (operator, a, b)``), ``"neg"``, ``"not"``, ``"call"``
            (``args = (name, *operands)``), ``"select"`` (``c ? a : b``).
        args: The operands (nodes, or strings for operators and names).
        kind: ``"double"`` or ``"int"`` (a truth value).
        code: The C text of a leaf.
        index: Its position in the graph (the order of recording, a topological order).
    """

    __slots__ = ("args", "code", "index", "kind", "op", "tracer")
    #: numpy defers to this class's reflected operators (``np.float64(2) * x``).
    __array_ufunc__ = None

    def __init__(self, tracer: Tracer, op: str, args: tuple, kind: str, code: str = "") -> None:
        self.tracer, self.op, self.args, self.kind, self.code = tracer, op, args, kind, code
        self.index = len(tracer.nodes)
        tracer.nodes.append(self)

    # --- arithmetic -----------------------------------------------------------------
    def _bin(self, op: str, other: object, swap: bool = False, kind: str = _DOUBLE) -> Expr:
        other = self.tracer.lift(other)
        a, b = (other, self) if swap else (self, other)
        return self.tracer.node("bin", (op, a, b), kind)

    def __add__(self, other: object) -> Expr:
        return self._bin("+", other)

    def __radd__(self, other: object) -> Expr:
        return self._bin("+", other, swap=True)

    def __sub__(self, other: object) -> Expr:
        return self._bin("-", other)

    def __rsub__(self, other: object) -> Expr:
        return self._bin("-", other, swap=True)

    def __mul__(self, other: object) -> Expr:
        return self._bin("*", other)

    def __rmul__(self, other: object) -> Expr:
        return self._bin("*", other, swap=True)

    def __truediv__(self, other: object) -> Expr:
        return self._bin("/", other)

    def __rtruediv__(self, other: object) -> Expr:
        return self._bin("/", other, swap=True)

    def __pow__(self, other: object) -> Expr:
        # Python's float ** is C's pow(): the same rounding
        return self.tracer.call("pow", self, other)

    def __neg__(self) -> Expr:
        return self.tracer.node("neg", (self,), _DOUBLE)

    def __pos__(self) -> Expr:
        return self

    def __abs__(self) -> Expr:
        return self.tracer.call("fabs", self)

    # --- comparisons and truth values ---------------------------------------------------
    def __lt__(self, other: object) -> Expr:
        return self._bin("<", other, kind=_INT)

    def __le__(self, other: object) -> Expr:
        return self._bin("<=", other, kind=_INT)

    def __gt__(self, other: object) -> Expr:
        return self._bin(">", other, kind=_INT)

    def __ge__(self, other: object) -> Expr:
        return self._bin(">=", other, kind=_INT)

    def __eq__(self, other: object) -> Expr:  # type: ignore[override]
        return self._bin("==", other, kind=_INT)

    def __ne__(self, other: object) -> Expr:  # type: ignore[override]
        return self._bin("!=", other, kind=_INT)

    __hash__ = object.__hash__

    def _logic(self, op: str, other: object, swap: bool = False) -> Expr:
        other = self.tracer.lift(other)
        if self.kind != _INT or other.kind != _INT:
            raise TracingError(f"'{op}' of a number: use it on comparisons only")
        return self._bin("&&" if op == "&" else "||", other, swap, kind=_INT)

    def __and__(self, other: object) -> Expr:
        return self._logic("&", other)

    def __rand__(self, other: object) -> Expr:
        return self._logic("&", other, swap=True)

    def __or__(self, other: object) -> Expr:
        return self._logic("|", other)

    def __ror__(self, other: object) -> Expr:
        return self._logic("|", other, swap=True)

    def __invert__(self) -> Expr:
        if self.kind != _INT:
            raise TracingError("'~' of a number: use it on comparisons only")
        return self.tracer.node("not", (self,), _INT)

    def __bool__(self) -> bool:
        raise TracingError(
            "a formula branched on a traced value (an 'if', 'and', 'or', 'min' or 'max' of "
            "numbers): write it with xp.where / xp.maximum / xp.minimum instead"
        )

    def __float__(self) -> float:
        raise TracingError("a traced value has no Python number")

    __int__ = __index__ = __float__  # type: ignore[assignment]

    def __getitem__(self, selector: object) -> Expr:
        """``value[cut]``: the value handed on through a :class:`Cut` (the verdict of a
        traced step; see :meth:`Cut.take`)."""
        if not isinstance(selector, Cut):
            raise TracingError("a traced value is a number: it has no items")
        return selector.take(self)

    def __repr__(self) -> str:
        return f"Expr({self.op}, #{self.index})"


class Cut:
    """A boundary between two generated functions inside one traced loop.

    The Newton iterations of :mod:`dpra_pin.kinematics.constraints` go on after a step
    with ``value[verdict]`` of their state when the stop record's verdict is neither
    ``True`` nor ``False`` (numpy arrays: the rows still open). A traced stop record
    returns a :class:`Cut`: each ``value[cut]`` becomes an output of the step traced so
    far and a fresh input of the next one, so that one step of the loop is traced once.

    Args:
        tracer: The graph.
        layout: The state handed on, in the iteration's order: ``(array name, length)``
            of each input array of the next function (e.g. ``x``, ``Lsq``, ``size``,
            ``M``).

    Attributes:
        outgoing: The values handed on (outputs of the step before the cut).
        incoming: Their inputs of the next step, ``{array name: tuple of inputs}``.
    """

    def __init__(self, tracer: Tracer, layout: Sequence[tuple[str, int]]) -> None:
        self.tracer = tracer
        self.outgoing: list = []
        self.incoming = {name: tracer.input(name, n) for name, n in layout}
        self._slots = [(name, i) for name, n in layout for i in range(n)]

    def take(self, value: object) -> Expr:
        """Hand ``value`` on: record it and return the next input of the layout."""
        if len(self.outgoing) == len(self._slots):
            raise TracingError(f"the iteration hands on more than {len(self._slots)} values")
        name, i = self._slots[len(self.outgoing)]
        self.outgoing.append(value)
        return self.incoming[name][i]

    def complete(self) -> bool:
        """Whether every slot of the layout was handed on."""
        return len(self.outgoing) == len(self._slots)


class Tracer:
    """The C-expression namespace: an expression graph and the functions of ``xp``.

    Attributes:
        nodes: Every node, in the order recorded.
        constants: ``{C name: (value, comment)}`` of the named constants used.
    """

    def __init__(self) -> None:
        self.nodes: list[Expr] = []
        self.constants: dict[str, tuple[float, str]] = {}
        self._memo: dict[tuple, Expr] = {}
        self._leaves: dict[str, Expr] = {}

    # --- leaves ---------------------------------------------------------------------------
    def _leaf(self, code: str) -> Expr:
        node = self._leaves.get(code)
        if node is None:
            node = self._leaves[code] = Expr(self, "leaf", (), _DOUBLE, code)
        return node

    def input(self, name: str, n: int) -> tuple[Expr, ...]:
        """``n`` new inputs ``name[0] .. name[n-1]``: the array parameter ``name`` of the
        function that reads them (several functions may each have a ``name`` of their
        own; :meth:`CFunction.source` checks that a function reads only its inputs)."""
        return tuple(Expr(self, "leaf", (), _DOUBLE, f"{name}[{i}]") for i in range(n))

    def constant(self, name: str, value: float, comment: str = "") -> Expr:
        """The named constant ``name`` (a ``#define`` of the header) of value ``value``."""
        value = float(value)
        known = self.constants.get(name)
        if known is not None and not (
            known[0] == value or (math.isnan(known[0]) and math.isnan(value))
        ):
            raise TracingError(f"the constant {name} has two values: {known[0]!r}, {value!r}")
        if known is None:
            self.constants[name] = (value, comment)
        return self._leaf(name)

    def lift(self, value: object) -> Expr:
        """A node of ``value``: itself, or the literal of a Python number."""
        if isinstance(value, Expr):
            if value.tracer is not self:
                raise TracingError("a value of another tracer")
            return value
        if isinstance(value, bool):
            return self._leaf("1" if value else "0")
        if isinstance(value, (int, float)) or hasattr(value, "__float__"):
            return self._leaf(literal(float(value)))
        raise TracingError(f"cannot trace a {type(value).__name__}")

    def node(self, op: str, args: tuple, kind: str) -> Expr:
        """The node ``op(args)``, merged with an equal one recorded before."""
        key = (op, kind, *(a.index if isinstance(a, Expr) else a for a in args))
        found = self._memo.get(key)
        if found is None:
            found = self._memo[key] = Expr(self, op, args, kind)
        return found

    def call(self, name: str, *args: object) -> Expr:
        """The C function ``name`` of the operands."""
        return self.node("call", (name, *(self.lift(a) for a in args)), _DOUBLE)

    # --- the namespace (the names of dpra_pin.kinematics.xp) ---------------------------------
    def sin(self, x: object) -> Expr:
        return self.call("sin", x)

    def cos(self, x: object) -> Expr:
        return self.call("cos", x)

    def sqrt(self, x: object) -> Expr:
        return self.call("sqrt", x)

    def atan2(self, y: object, x: object) -> Expr:
        return self.call("atan2", y, x)

    def asin(self, x: object) -> Expr:
        return self.call("asin", x)

    def acos(self, x: object) -> Expr:
        return self.call("acos", x)

    def hypot(self, x: object, y: object) -> Expr:
        return self.call("hypot", x, y)

    def isfinite(self, x: object) -> Expr:
        return self.node("call", ("isfinite", self.lift(x)), _INT)

    def where(self, condition: object, a: object, b: object) -> Expr:
        """``condition ? a : b``."""
        c = self.lift(condition)
        if c.kind != _INT:
            raise TracingError("where() needs a comparison as its condition")
        return self.node("select", (c, self.lift(a), self.lift(b)), _DOUBLE)

    def maximum(self, a: object, b: object) -> Expr:
        """Python's ``max(a, b)``: ``b`` if ``b > a``, else ``a`` (NaN in ``a`` stays)."""
        a, b = self.lift(a), self.lift(b)
        return self.where(b > a, b, a)

    def minimum(self, a: object, b: object) -> Expr:
        """Python's ``min(a, b)``: ``b`` if ``b < a``, else ``a``."""
        a, b = self.lift(a), self.lift(b)
        return self.where(b < a, b, a)

    def clip(self, x: object, lo: object, hi: object) -> Expr:
        """``lo`` below it, ``hi`` above, else ``x`` (NaN stays NaN)."""
        x = self.lift(x)
        return self.where(x < lo, lo, self.where(x > hi, hi, x))

    def reciprocal(self, x: object, ok: object) -> Expr:
        """``1 / x`` where ``ok``, else NaN."""
        return self.where(ok, 1.0 / self.lift(x), math.nan)

    def absmax(self, values: Iterable) -> Expr:
        """The largest ``|v|``, as Python's ``max(map(abs, values))``."""
        it = iter(values)
        best = abs(self.lift(next(it)))
        for v in it:
            best = self.maximum(best, abs(self.lift(v)))
        return best


@dataclass(frozen=True)
class CFunction:
    """A generated C function: its inputs and outputs, written as straight-line C.

    Attributes:
        name: The C name (``static``).
        inputs: ``(array name, input nodes)`` per ``const double`` array parameter.
        outputs: ``(array name, values)`` per ``double`` array parameter written.
        returns: A truth value returned as ``int`` (``None``: the function is ``void``).
        doc: Its comment.
    """

    name: str
    inputs: tuple[tuple[str, tuple], ...]
    outputs: tuple[tuple[str, tuple], ...]
    returns: Expr | None = None
    doc: str = ""

    def source(self, tracer: Tracer) -> str:
        """The C text of the function.

        Raises:
            TracingError: An output depends on an input that is not one of this function's.
        """
        allowed = {id(x) for _, xs in self.inputs for x in xs}
        for array, xs in self.inputs:
            if any(x.code != f"{array}[{i}]" for i, x in enumerate(xs)):
                raise TracingError(f"{self.name}: the inputs of {array} are not {array}[i]")
        roots = [tracer.lift(v) for _, vs in self.outputs for v in vs]
        if self.returns is not None:
            roots.append(self.returns)
        needed = _needed(roots)
        for node in needed:
            if node.op == "leaf" and "[" in node.code and id(node) not in allowed:
                raise TracingError(f"{self.name} reads {node.code}, not one of its inputs")
        uses: dict[int, int] = {}
        for node in needed:
            for a in node.args:
                if isinstance(a, Expr):
                    uses[a.index] = uses.get(a.index, 0) + 1
        for r in roots:
            uses[r.index] = uses.get(r.index, 0) + 2  # an output is always a named value
        names: dict[int, str] = {}
        body: list[str] = []
        for node in sorted(needed, key=lambda n: n.index):
            if node.op == "leaf":
                continue
            text = _render(node, names)
            if uses.get(node.index, 0) == 1 and node.op != "call" and len(text) <= _INLINE:
                names[node.index] = text  # inlined into its one use
                continue
            name = f"{'b' if node.kind == _INT else 't'}{len(body)}"
            body.append(f"    const {node.kind} {name} = {_strip(text)};")
            names[node.index] = name
        for array, values in self.outputs:
            for i, v in enumerate(values):
                body.append(f"    {array}[{i}] = {_strip(_ref(tracer.lift(v), names))};")
        params = [f"const double {a}[{len(xs)}]" for a, xs in self.inputs]
        params += [f"double {a}[{len(vs)}]" for a, vs in self.outputs]
        used = {n.code.split("[")[0] for n in needed if n.op == "leaf"}
        unused = [f"    (void){a};" for a, _ in self.inputs if a not in used]
        if self.returns is not None:
            body.append(f"    return {_strip(_ref(self.returns, names))};")
        head = "static int" if self.returns is not None else "static void"
        doc = f"/* {self.doc} */\n" if self.doc else ""
        signature = f"{head} {self.name}({', '.join(params) or 'void'})"
        return doc + signature + "\n{\n" + "\n".join(unused + body) + "\n}\n"


def _needed(roots: Sequence[Expr]) -> list[Expr]:
    """Every node the roots depend on (themselves included)."""
    seen: dict[int, Expr] = {}
    stack = list(roots)
    while stack:
        node = stack.pop()
        if node.index in seen:
            continue
        seen[node.index] = node
        stack.extend(a for a in node.args if isinstance(a, Expr))
    return list(seen.values())


def _ref(node: Expr, names: dict[int, str]) -> str:
    """The C text that refers to ``node``: its leaf code or its name (or inlined text)."""
    return node.code if node.op == "leaf" else names[node.index]


def _render(node: Expr, names: dict[int, str]) -> str:
    """The C expression of a node whose operands are named (or inlined), parenthesised."""
    args = [_ref(a, names) if isinstance(a, Expr) else a for a in node.args]
    if node.op == "bin":
        op, a, b = args
        return f"({a} {op} {b})"
    if node.op == "neg":
        return f"(-{args[0]})"
    if node.op == "not":
        return f"(!{args[0]})"
    if node.op == "select":
        return f"({args[0]} ? {args[1]} : {args[2]})"
    if node.op == "call":
        name = _CALLS.get(args[0], args[0])
        return f"{name}({', '.join(args[1:])})"
    raise TracingError(f"unknown node {node.op}")  # pragma: no cover


def _strip(text: str) -> str:
    """``text`` without one pair of enclosing parentheses (a statement needs none)."""
    if text.startswith("(") and text.endswith(")"):
        depth = 0
        for i, ch in enumerate(text):
            depth += ch == "("
            depth -= ch == ")"
            if depth == 0 and i < len(text) - 1:
                return text
        return text[1:-1]
    return text
