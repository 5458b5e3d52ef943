"""From SymPy expressions to ops-generic Python source (the SymForce discipline).

A :class:`Law` is a named SymPy expression (or tuple of them) with an ordered argument list.
:func:`render_module` prints a list of laws as one Python module whose functions take an
``ops`` namespace first (see :mod:`sptoc.ops`), so the same code runs on floats, NumPy arrays
and CasADi symbols. SymPy's stock printers emit Python ternaries for ``sign``/``Piecewise``,
which break on CasADi symbols; :class:`OpsPrinter` prints those as ``ops.sign``/``ops.if_else``.

Output is deterministic: common subexpressions by ``sympy.cse(order='canonical')`` with numbered
``_cN`` names, floats by ``repr``, and nothing ordered by hash.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.codegen.cfunctions import log1p
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter

_UNARY = {
    "Abs": "fabs",
    "sign": "sign",
    "log": "log",
    "exp": "exp",
    "sin": "sin",
    "cos": "cos",
    "log1p": "log1p",
    "floor": "floor",
}


class OpsPrinter(StrPrinter):
    """Prints SymPy expressions as Python that calls ``ops.<primitive>`` for non-arithmetic."""

    def _print_Symbol(self, expr):
        return expr.name

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr))

    def _print_Integer(self, expr):
        return str(int(expr))

    def _print_NumberSymbol(self, expr):
        return repr(float(expr))

    _print_Pi = _print_NumberSymbol
    _print_Exp1 = _print_NumberSymbol

    def _print_Pow(self, expr, rational=False):
        base, ex = expr.as_base_exp()
        b = self.parenthesize(base, PRECEDENCE["Pow"], strict=True)
        if ex == sp.S.Half:
            return f"ops.sqrt({self._print(base)})"
        if ex == -sp.S.Half:
            return f"(1.0/ops.sqrt({self._print(base)}))"
        if ex == -1:
            return f"(1.0/{b})"
        if ex.is_Integer:
            return f"{b}**{int(ex)}"
        return f"{b}**({self._print(ex)})"

    def _print_Function(self, expr):
        name = type(expr).__name__
        if name in _UNARY:
            (arg,) = expr.args
            return f"ops.{_UNARY[name]}({self._print(arg)})"
        if name == "atan2":
            return f"ops.atan2({self._print(expr.args[0])}, {self._print(expr.args[1])})"
        raise NotImplementedError(f"no ops primitive for function {name}")

    _print_Abs = _print_Function
    _print_sign = _print_Function
    _print_log = _print_Function
    _print_exp = _print_Function

    def _fold(self, prim, args):
        out = self._print(args[-1])
        for a in reversed(args[:-1]):
            out = f"ops.{prim}({self._print(a)}, {out})"
        return out

    def _print_Min(self, expr):
        return self._fold("fmin", list(sp.ordered(expr.args)))

    def _print_Max(self, expr):
        return self._fold("fmax", list(sp.ordered(expr.args)))

    def _print_And(self, expr):
        return self._fold("logic_and", list(expr.args))

    def _print_Or(self, expr):
        return self._fold("logic_or", list(expr.args))

    def _print_Relational(self, expr):
        return f"({self._print(expr.lhs)} {expr.rel_op} {self._print(expr.rhs)})"

    def _print_Piecewise(self, expr):
        pieces = list(expr.args)
        last_val, last_cond = pieces[-1]
        if last_cond != sp.true:
            raise ValueError("a generated Piecewise needs a final (otherwise) branch")
        out = self._print(last_val)
        for val, cond in reversed(pieces[:-1]):
            out = f"ops.if_else({self._print(cond)}, {self._print(val)}, {out})"
        return out


@dataclass(frozen=True)
class Law:
    """A function to generate: ``name(ops, *args) -> outputs``.

    ``outputs`` is one expression or a tuple of them (the function then returns a tuple).
    ``equation`` is the paper's equation number(s) it implements, e.g. ``"(17)"``.
    """

    name: str
    args: tuple[sp.Symbol, ...]
    outputs: sp.Expr | tuple[sp.Expr, ...]
    equation: str
    doc: str
    #: Sampling box for the generated-vs-SymPy tests: ((arg name, low, high), ...). Arguments
    #: not named are drawn from (-2, 2); give positive ranges for T, K, gains and the like.
    domain: tuple[tuple[str, float, float], ...] = ()
    #: Named intermediate results of a composed law, ((symbol, expression), ...): each becomes
    #: one assignment ``symbol = ...`` (common subexpressions shared within it only), in order;
    #: later steps and the outputs may use the earlier symbols. This keeps each stage of a
    #: composition computed exactly as it would be on its own.
    steps: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()

    def sample_box(self) -> list[tuple[float, float]]:
        box = {name: (lo, hi) for name, lo, hi in self.domain}
        return [box.get(a.name, (-2.0, 2.0)) for a in self.args]

    @property
    def output_list(self) -> list[sp.Expr]:
        return list(self.outputs) if isinstance(self.outputs, tuple) else [self.outputs]

    def expanded_outputs(self):
        """The outputs with the steps substituted: expressions of the arguments only."""
        outs = self.outputs
        for sym, expr in reversed(self.steps):
            outs = (
                tuple(sp.sympify(o).subs(sym, expr) for o in outs)
                if isinstance(outs, tuple)
                else sp.sympify(outs).subs(sym, expr)
            )
        return outs

    def lambdify_reference(self):
        """A plain SymPy->NumPy evaluation of the same expression (no CSE, no printer): tests."""
        mods = [{"log1p": __import__("numpy").log1p}, "numpy"]
        return sp.lambdify(self.args, self.expanded_outputs(), modules=mods)


def render_function(law: Law) -> str:
    printer = OpsPrinter()
    arg_names = [a.name for a in law.args]
    outs = [sp.sympify(e) for e in law.output_list]
    known = list(arg_names)
    for sym, expr in law.steps:
        _check_free(law, [sp.sympify(expr)], known)
        known.append(sym.name)
    _check_free(law, outs, known)
    names = sp.numbered_symbols("_c")
    lines = [f"def {law.name}(ops, {', '.join(arg_names)}):"]
    doc = law.doc.strip().replace('"""', "'''")
    lines.append(f'    """{doc}')
    lines.append("")
    lines.append(f"    Paper: eq. {law.equation}. Generated by `sptoc derive`; do not edit.")
    lines.append('    """')
    for sym, expr in law.steps:
        repl, (reduced_step,) = sp.cse([expr], symbols=names, order="canonical")
        for tmp, sub in repl:
            lines.append(f"    {tmp.name} = {printer.doprint(sub)}")
        lines.append(f"    {sym.name} = {printer.doprint(reduced_step)}")
    repl, reduced = sp.cse(outs, symbols=names, order="canonical")
    for sym, sub in repl:
        lines.append(f"    {sym.name} = {printer.doprint(sub)}")
    rendered = [printer.doprint(e) for e in reduced]
    if isinstance(law.outputs, tuple):
        lines.append(
            f"    return ({', '.join(rendered)},)"
            if len(rendered) == 1
            else f"    return ({', '.join(rendered)})"
        )
    else:
        lines.append(f"    return {rendered[0]}")
    return "\n".join(lines) + "\n"


def _check_free(law: Law, exprs, known: list[str]) -> None:
    free = set().union(*(e.free_symbols for e in exprs))
    missing = sorted(s.name for s in free if s.name not in known)
    if missing:
        raise ValueError(f"law {law.name}: free symbols not in args: {missing}")


def render_module(module: str, title: str, laws: list[Law]) -> str:
    header = (
        f"# Generated by `sptoc derive` from derivations/{module}.py. Do not edit:\n"
        f"# change the derivation and run `sptoc derive` (CI runs `sptoc derive --check`).\n"
        f'"""{title}: generated, ops-generic laws (see derivations/{module}.py)."""\n'
    )
    body = "\n\n".join(render_function(law) for law in laws)
    names = ", ".join(f'"{law.name}"' for law in laws)
    return f"{header}\n__all__ = [{names}]\n\n\n{body}"


__all__ = ["Law", "OpsPrinter", "log1p", "render_function", "render_module"]
