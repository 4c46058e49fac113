"""The generated Python module: the plan printed with sympy's Python code printer.

The module needs numpy alone. Its model functions work on Python floats with `math`'s sine and
cosine (faster per call than numpy's on scalars) and return numpy arrays; the solvers solve the
report's KKT system with numpy.linalg.solve.
"""
from __future__ import annotations

import string
import textwrap

import sympy as sp
from sympy.core.mul import _keep_coeff
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.pycode import PythonCodePrinter

from ..lines import one_line
from .common import CostPlan, Plan, Routine, wrapped

WIDTH = 99  # longest line before an expression is wrapped at its terms
INDENT = "    "
# What each rule minimises, and its weight, as the docstrings say it.
RULES = {
    "joint": ("1/2 q̈ᵀ q̈", "W = I on q̈"),
    "absolute": ("1/2 θ̈ᵀ θ̈ = 1/2 q̈ᵀ AᵀA q̈, with θ̈ = A q̈ the absolute link accelerations",
                 "W = AᵀA on q̈"),
    "inertia": ("1/2 q̈ᵀ M(q) q̈", "W = M(q) on q̈"),
    "torque": ("1/2 τᵀ τ", "W = I on τ"),
    "weight": ("1/2 q̈ᵀ W q̈", "the assignment's W on q̈"),
    "torque_weight": ("1/2 τᵀ W τ", "the assignment's W on τ"),
}


class Printer(PythonCodePrinter):
    """sympy's Python printer, writing l*m/2 rather than (1/2)*l*m, and functions unqualified
    (the module imports them from math)."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": False})

    def _print_Mul(self, expr):
        c, rest = expr.as_coeff_Mul()
        if c.is_Rational and c.q != 1 and rest is not sp.S.One:
            top = _keep_coeff(sp.Integer(abs(c.p)), rest)
            sign = "-" if c < 0 else ""
            return f"{sign}{self.parenthesize(top, PRECEDENCE['Mul'], strict=True)}/{c.q}"
        return super()._print_Mul(expr)


def literal(text: str) -> str:
    """Any text as a Python string literal: `repr`'s escapes (every character that is not
    printable, the quote and the backslash escaped; the rest as it is), in double quotes as the
    rest of the module writes them. Every text the module holds as data passes here.

    >>> print(literal('a "b"\\n\\x00é'))
    "a \\"b\\"\\n\\x00é"
    """
    return '"' + "".join(ch if ch.isprintable() and ch not in '"\\' else
                         "\\" + ch if ch in '"\\' else repr(ch)[1:-1]
                         for ch in str(text)) + '"'


def comment(text: str, *, indent: str = "", width: int | None = None) -> list[str]:
    """Any text as Python comment lines (`# `, on one line or wrapped at `width`): its line
    breaks and control characters removed (lines.one_line), so that it cannot end the comment.
    Every text the module shows a reader (titles, labels, units, descriptions, the source's
    path) passes here; none goes into a docstring."""
    words = one_line(text)
    if width is None:
        return [f"{indent}# {words}"]
    return textwrap.wrap(words, width, initial_indent=f"{indent}# ",
                         subsequent_indent=f"{indent}# ", break_on_hyphens=False,
                         break_long_words=False) or [f"{indent}#"]


def number(printer: Printer, value: sp.Expr) -> str:
    """An exact constant as code: a rational as the nearest float (9.81), else its expression."""
    value = sp.sympify(value)
    if value.is_Rational:
        return repr(float(value))
    return printer.doprint(value)


def _statement(printer: Printer, name: str, expr: sp.Expr) -> list[str]:
    return wrapped(name, expr, printer.doprint, indent=INDENT, width=WIDTH, open_="(",
                   close=")")


def _paragraph(text: str, indent: str = INDENT) -> list[str]:
    return textwrap.wrap(text, WIDTH, initial_indent=indent, subsequent_indent=indent,
                         break_on_hyphens=False)


def _reads(parameters) -> str:
    """What a docstring says of `params`."""
    if not parameters:
        return "params is accepted for a uniform call and not read."
    text = ("params: parameter values by name, overriding PARAMS (this function reads "
            + ", ".join(p.name for p in parameters) + ").")
    missing = [p.name for p in parameters if p.value is None]
    if missing:
        text += (f" {', '.join(missing)} {'has' if len(missing) == 1 else 'have'} no value in "
                 "the assignment: params must give " + ("it." if len(missing) == 1 else "them."))
    return text


def _inputs(plan: Plan) -> dict[str, str]:
    """What a model function's docstring says of q and qd."""
    n = plan.n
    if not plan.prismatic:
        return {"q": f"q, the joint angles (rad, {n} entries)",
                "qd": f"qd, the joint velocities (rad/s, {n})"}
    return {"q": f"q, the joint variables ({plan.units('q')}; {n} entries)",
            "qd": f"qd, their rates ({plan.units('qd')}; {n})"}


def _unicode(unit: str) -> str:
    return unit.replace("^2", "²")


def _unpack(names, right: str) -> str:
    names = list(names)
    return f"{INDENT}{', '.join(names)}{',' if len(names) == 1 else ''} = {right}"


def _routine(plan: Plan, r: Routine, printer: Printer) -> list[str]:
    n = plan.n
    rows, cols = r.shape
    shape = f"{rows}" if r.is_vector else f"{rows}×{cols}"
    inputs = " and ".join(_inputs(plan)[x] for x in r.inputs)
    out = [f"def {r.name}({', '.join(f'{x}: ArrayLike' for x in r.inputs)}, "
           "params: Mapping[str, float] | None = None) -> np.ndarray:",
           *_paragraph(f'"""The {plan.title_of(r.name)}: {shape} ({plan.units(r.name)}).'),
           "",
           *_paragraph(f"Takes {inputs}; {_reads(r.parameters)}"),
           f'{INDENT}"""']
    if r.parameters:
        out.append(_unpack((p.local for p in r.parameters), "_parameters(params, " + ", ".join(
            literal(p.name) for p in r.parameters) + ")"))
    for x in r.inputs:
        if any(r.joints[x]):
            out.append(_unpack((u or "_" for u in r.joints[x]), f"_vector({x}, N, {literal(x)})"))
    for name, expr in (*r.steps, *r.values):
        out += _statement(printer, name, expr)
    cell = lambda e: e or "0.0"  # noqa: E731
    if r.is_vector:
        out.append(f"{INDENT}return np.array([{', '.join(cell(row[0]) for row in r.entries)}])")
    else:
        out.append(f"{INDENT}return np.array([")
        out += [f"{INDENT * 2}[{', '.join(cell(e) for e in row)}]," for row in r.entries]
        out.append(f"{INDENT}])")
    return out


def _solver(plan: Plan, c: CostPlan, printer: Printer) -> list[str]:
    n = plan.n
    minimises, weight = RULES[c.rule]
    on = "q̈" if c.kind == "acceleration" else "τ"
    pad = " " * (len(c.python) + 5)
    out = [*(comment(f"Cost {c.row}: {c.label}", width=WIDTH) if c.label else []),
           f"def {c.python}(q: ArrayLike, qd: ArrayLike, pdd: ArrayLike,",
           f"{pad}params: Mapping[str, float] | None = None",
           f"{pad}) -> tuple[np.ndarray, np.ndarray, np.ndarray]:",
           *_paragraph(f'"""Cost {c.row}: the q̈ that minimises {minimises} ({weight}) '
                       "subject to J(q) q̈ = p̈ − J̇(q, q̇) q̇."),
           "",
           *_paragraph(f"Takes the state q ({plan.units('q')}), qd ({plan.units('qd')}) ({n} "
                       f"entries each) and the desired {plan.point} acceleration pdd (m/s², "
                       f"{plan.rows}); {_reads(plan.parameters)} Returns (qdd, tau, lam): q̈ "
                       f"({_unicode(plan.units('qdd'))}), τ = M q̈ + C q̇ + g "
                       f"({plan.units('tau')}) and the multiplier λ of the constraint."),
           f'{INDENT}"""',
           f"{INDENT}Mq, h, Jq, b = _task(q, qd, pdd, params)"]
    if c.weight is not None:
        if c.parameters:
            out.append(_unpack((p.local for p in c.parameters), "_parameters(params, "
                               + ", ".join(literal(p.name) for p in c.parameters) + ")"))
        out.append(f"{INDENT}W = np.array([  # on {on}")
        out += [f"{INDENT * 2}[{', '.join(number(printer, e) for e in c.weight.row(i))}],"
                for i in range(n)]
        out.append(f"{INDENT}])")
    elif c.rule == "absolute":
        out += [f"{INDENT}A = np.tril(np.ones((N, N)))  # θ̈ = A q̈", f"{INDENT}W = A.T @ A"]
    elif c.rule == "inertia":
        out.append(f"{INDENT}W = Mq")
    else:
        out.append(f"{INDENT}W = np.eye(N)  # on {on}")
    if c.kind == "acceleration":
        out.append(f"{INDENT}return _kkt(W, np.zeros(N), Mq, h, Jq, b)")
    else:  # 1/2 (M q̈ + h)ᵀ W (M q̈ + h) = 1/2 q̈ᵀ (MᵀWM) q̈ + (MᵀWh)ᵀ q̈ + const
        out.append(f"{INDENT}return _kkt(Mq.T @ W @ Mq, Mq.T @ W @ h, Mq, h, Jq, b)")
    return out


# string.Template: $rows, the task's, and the units of the joints' variables
HELPERS = '''\
def _parameters(params: Mapping[str, float] | None, *names: str) -> list[float]:
    """The values of `names`: from params where it gives them, else from PARAMS."""
    if params:
        unknown = sorted(set(params) - set(PARAMS))
        if unknown:
            raise ValueError(f"unknown parameter(s) {', '.join(unknown)}; "
                             f"accepted: {', '.join(PARAMS)}")
    values = []
    for name in names:
        value = params.get(name, PARAMS[name]) if params else PARAMS[name]
        if value is None:
            raise ValueError(f"parameter {name!r} has no value in the assignment: "
                             f"pass it in params, e.g. params={{{name!r}: 1.0}}")
        values.append(float(value))
    return values


def _vector(x: ArrayLike, n: int, name: str) -> list[float]:
    """x as n floats, or a ValueError naming the argument."""
    v = np.asarray(x, dtype=float)
    if v.size != n:
        raise ValueError(f"{name} must have {n} entries, got shape {v.shape}")
    return v.reshape(n).tolist()


def _task(q: ArrayLike, qd: ArrayLike, pdd: ArrayLike, params: Mapping[str, float] | None
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """M(q), h = C(q, q̇) q̇ + g(q), J(q) and b = p̈ − J̇(q, q̇) q̇ at one state."""
    h = C(q, qd, params) @ np.asarray(_vector(qd, N, "qd")) + g(q, params)
    b = np.asarray(_vector(pdd, $rows, "pdd")) - Jdot_qd(q, qd, params)
    return M(q, params), h, J(q, params), b


def _kkt(H: np.ndarray, f: np.ndarray, Mq: np.ndarray, h: np.ndarray, Jq: np.ndarray,
         b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The minimiser of 1/2 q̈ᵀ H q̈ + fᵀ q̈ subject to J q̈ = b, from the KKT conditions
    H q̈ + f = Jᵀ λ, J q̈ = b: [[H, −Jᵀ], [J, 0]] [q̈; λ] = [−f; b]. Returns (q̈, τ, λ)."""
    K = np.block([[H, -Jq.T], [Jq, np.zeros(($rows, $rows))]])
    z = np.linalg.solve(K, np.concatenate([-f, b]))
    qdd, lam = z[:N], z[N:]
    return qdd, Mq @ qdd + h, lam


def tables(params: Mapping[str, float] | None = None) -> str:
    """The report's tables at STATE: q̈ and τ per cost with their norms, and λ per cost."""
    q, qd, pdd = STATE["q"], STATE["qd"], STATE["pdd"]
    if pdd is None:
        raise ValueError("the assignment's p̈ depends on a parameter without a value: "
                         "call the solvers with a p̈ of your own")
    solved = {cid: SOLVERS[cid](q, qd, pdd, params) for cid in COSTS}
    values = dict(PARAMS, **(params or {}))
    lines = [NAME,
             "parameters: " + (", ".join(f"{k} = {v:.15g}" for k, v in values.items())
                               or "none"),
             "q   = (" + ", ".join(f"{x:.15g}" for x in q) + ") $q",
             "qd  = (" + ", ".join(f"{x:.15g}" for x in qd) + ") $qd",
             "pdd = (" + ", ".join(f"{x:.15g}" for x in pdd) + ") m/s^2"]
    heads = (("Joint accelerations qdd per cost ($qdd)", "qdd", N, "|qdd|"),
             ("Joint torques tau per cost ($tau)", "tau", N, "|tau|"),
             ("Lagrange multipliers lambda per cost", "lambda", $rows, None))
    for k, (title, symbol, size, norm) in enumerate(heads):
        lines += ["", title, f"{'cost':<{LABEL}}"
                  + "".join(f"{symbol + str(i + 1):>{COLUMN}}" for i in range(size))
                  + (f"{norm:>{COLUMN}}" if norm else "")]
        for cid, label in COSTS.items():
            x = solved[cid][k]
            lines.append(f"{label:<{LABEL}}" + "".join(f"{v:{COLUMN}.15g}" for v in x)
                         + (f"{np.linalg.norm(x):{COLUMN}.15g}" if norm else ""))
    return "\\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Print the tables; arguments name=value change parameters."""
    params = {}
    for arg in sys.argv[1:] if argv is None else argv:
        name, _, value = arg.partition("=")
        try:
            params[name] = float(value)
        except ValueError:
            print(f"usage: {USAGE} (parameters: {', '.join(PARAMS)}); got {arg!r}",
                  file=sys.stderr)
            return 2
    try:
        print(tables(params))
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
'''


def module(plan: Plan) -> str:
    """The text of <stem>.py."""
    printer = Printer()
    n = plan.n
    body: list[str] = []
    for r in plan.routines:
        body += ["", ""] + _routine(plan, r, printer)
    for c in plan.costs:
        body += ["", ""] + _solver(plan, c, printer)
    params = ["PARAMS: dict[str, float | None] = {  # None: no value, every call must give one"]
    for p in plan.parameters:
        value = "None" if p.value is None else number(printer, p.value)
        note = ", ".join(x for x in (one_line(p.unit), one_line(p.description)) if x)
        params.append(f"    {literal(p.name)}: {value}," + (comment(note, indent="  ")[0]
                                                             if note else ""))
    params.append("}")
    state = ["STATE: dict[str, np.ndarray | None] = {"]
    for key, values in (("q", plan.q), ("qd", plan.qd), ("pdd", plan.pdd)):
        text = "None" if values is None else \
            f"np.array([{', '.join(number(printer, v) for v in values)}])"
        state.append(f"    {literal(key)}: {text},")
    state.append("}")
    costs = ["COSTS: dict[str, str] = {  # cost id: its row in the report's tables"]
    costs += [f"    {literal(c.id)}: {literal(c.row)},  # {RULES[c.rule][1]}" for c in plan.costs]
    costs.append("}")
    label = max(len("cost"), *(len(c.row) for c in plan.costs)) + 2
    imports = sorted(printer.module_imports.get("math", set()))
    missing = plan.missing
    file = plan.names.python_file
    # What the assignment's author wrote (its title, its path) is in comments, not in the
    # docstring, where a quote or a backslash of theirs would be code.
    top = comment(f"{plan.name}: {plan.title}", width=WIDTH) + comment(
        f"Generated by derivations {plan.code_version} from {plan.source} (sha256 "
        f"{plan.sha256}) out of the report's symbolic model; regenerate it rather than edit "
        "it.", width=WIDTH)
    for sentence in plan.arm:
        top += comment(sentence, width=WIDTH)
    doc = [f'"""{plan.name}: the model and the solutions of the assignment as code.']
    doc += [""] + _paragraph(
        "M, C, g, J, Jdot_qd and p evaluate the model at a state; solve_<cost> returns (q̈, τ, λ) "
        "for one cost, solving the report's KKT system. Every function takes the parameter "
        "values as a dict `params`, whose entries override the assignment's (PARAMS)"
        + (f"; {', '.join(missing)} {'has' if len(missing) == 1 else 'have'} no value there, so "
           "every call must give " + ("it." if len(missing) == 1 else "them.") if missing
           else "."), "")
    doc += [""] + _paragraph(f"`python {file}` prints the report's tables at the assignment's "
                             f"state (STATE); `python {file} name=value ...` the same with "
                             "parameters changed.", "")
    if not missing and plan.pdd is not None:
        doc += ["", f">>> qdd, tau, lam = {plan.costs[0].python}(**STATE)",
                '>>> M(STATE["q"]).shape', f"({n}, {n})"]
    head = [*top, *doc, '"""',
            "from __future__ import annotations",
            "",
            "import sys",
            "from collections.abc import Mapping",
            f"from math import {', '.join(imports)}",
            "",
            "import numpy as np",
            "from numpy.typing import ArrayLike",
            "",
            f"NAME = {literal(plan.name)}",
            f"USAGE = {literal(f'python {file} [name=value ...]')}",
            f"N = {n}  # joints",
            *params, *state, *costs,
            f"LABEL, COLUMN = {label}, 22  # widths of the tables' columns"]
    solvers = ["SOLVERS = {"] + [f"    {literal(c.id)}: {c.python}," for c in plan.costs] + ["}"]
    helpers = string.Template(HELPERS).substitute(
        rows=plan.rows, **{k: plan.units(k) for k in ("q", "qd", "qdd", "tau")})
    return "\n".join(head + body + ["", ""] + solvers + ["", ""]) + "\n" + helpers
