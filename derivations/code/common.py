"""What the generated code computes, shared by its Python and MATLAB printers.

`plan(assignment, model)` turns each matrix of the symbolic model into a `Routine`: named
intermediates in evaluation order (the sines and cosines of partial sums of joint angles first,
c23 = cos(q2 + q3) as a roboticist writes them, then the common subexpressions sympy.cse finds)
and named entries (M11, M12, ...); a large model's C is written from the Christoffel symbols
of M's derivatives instead (`christoffel`). The costs become `CostPlan`s: the weight and
whether it acts on q̈ or on τ; the solvers solve the report's KKT system numerically from M, C,
g, J and J̇q̇.
"""
from __future__ import annotations

import dataclasses
import heapq
import keyword
import re
import unicodedata
from collections import Counter
from dataclasses import dataclass

import sympy as sp

from ..notation import cost_letters
from ..spec.assignment import Assignment, Cost
from ..spec.chain import Chain
from ..symbolic.model import Model
from .names import MODEL, Names, NameClash, names as _names

TITLES = {  # {point}: the tip of a planar arm, the tool point of a spatial one
    "M": "inertia matrix M(q)",
    "C": "Coriolis matrix C(q, q̇) (from the Christoffel symbols of M)",
    "g": "gravity vector g(q)",
    "J": "Jacobian J(q) of the {point} position",
    "Jdot_qd": "drift J̇(q, q̇) q̇ of the {point} acceleration",
    "p": "{point} position p(q)",
}
UNITS = {"M": "kg m^2", "C": "kg m^2/s", "g": "N m", "J": "m", "Jdot_qd": "m/s^2", "p": "m",
         "q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "tau": "N m"}
# The units where a prismatic joint's variable (m) takes the place of an angle (rad): in its
# row or column, and where two such cross.
PRISMATIC_UNITS = {"M": ("kg m", "kg"), "C": ("kg m/s", "kg/s"), "g": ("N",), "J": ("1",),
                   "q": ("m",), "qd": ("m/s",), "qdd": ("m/s^2",), "tau": ("N",)}
# Names the generated code uses for itself, or that Python or MATLAB reserve: a parameter with
# one of these names gets a trailing '_' in the code (its key in `params` stays its own).
OWN = {"q", "qd", "pdd", "params", "values", "n", "A", "M", "J", "W", "H", "f", "K", "z", "h",
       "b", "qdd", "tau", "lam", "lambda", "np", "math", "cos", "sin", "sqrt", "pi", "main",
       "tables", "PARAMS", "STATE", "COSTS", "SOLVERS", "NAME", "USAGE", "N", "LABEL", "COLUMN",
       "annotations", "ArrayLike", "Mapping"}
MATLAB_RESERVED = {"break", "case", "catch", "classdef", "continue", "else", "elseif", "end",
                   "for", "function", "global", "if", "otherwise", "parfor", "persistent",
                   "return", "spmd", "switch", "try", "while", "zeros", "eye", "ones", "tril",
                   "numel", "error", "struct", "isfield", "isempty", "fieldnames", "fprintf",
                   "disp", "exist", "nargin", "norm", "reshape", "size", "i", "j", "inf", "nan",
                   "ans", "eps", "strjoin", "sprintf", "num2str", "mat2str", "setfield"}
PYTHON_RESERVED = set(keyword.kwlist) | {"float", "len", "dict", "list", "tuple", "str", "int",
                                         "print", "range", "sorted", "set", "zip", "map", "abs",
                                         "sum", "max", "min", "ValueError", "None", "True",
                                         "False", "sys"}
# Patterns of the code's own local names: joint angles and rates, sines and cosines of partial
# sums, temporaries, matrix entries.
OWN_PATTERN = re.compile(r"^(q\d+|qd\d+|[cs]\d+(_\d+)*|x\d+|(M|C|g|J|Jdot_qd|p|dM)\d+(_\d+)*)$")
# Past this many terms in all (a seven-joint arm's C has 47,000, the arms of the course at most a
# few hundred) C is generated from the Christoffel symbols of M's derivatives (`christoffel`),
# not entry by entry: sympy.cse alone takes minutes on such entries.
CHRISTOFFEL_TERMS = 2000
# Past this many temporaries of sympy.cse (a seven-joint arm's M has 1,247, the arms of the course
# at most a hundred) those not worth a name are put back in one pass (`_put_back_once`), not one
# by one (which takes minutes there).
PUT_BACK_TEMPORARIES = 500


@dataclass(frozen=True)
class Parameter:
    name: str                 # the key in `params`, as in the assignment
    local: str                # the variable the code reads it into
    value: sp.Expr | None     # the assignment's exact value; None: the caller must give one
    unit: str
    description: str


@dataclass(frozen=True)
class Routine:
    """One function of the model: `steps` (name, expression) in order, then the entries."""
    name: str                              # M, C, g, J, Jdot_qd, p
    inputs: tuple[str, ...]                # ("q",) or ("q", "qd")
    shape: tuple[int, int]
    parameters: tuple[Parameter, ...]      # those the expressions read, in the file's order
    joints: dict[str, tuple[str | None, ...]]  # input -> the names its entries are read into
    steps: tuple[tuple[str, sp.Expr], ...]
    entries: tuple[tuple[str | None, ...], ...]  # name of entry (i, j), None for a zero
    values: tuple[tuple[str, sp.Expr], ...]      # each named entry once (the upper triangle
                                                 # of a symmetric matrix), row by row
    symmetric: bool

    @property
    def is_vector(self) -> bool:
        return self.shape[1] == 1


@dataclass(frozen=True)
class CostPlan:
    id: str
    letter: str               # as the report's tables name it: "A (joint)"
    kind: str                 # "acceleration": W on q̈; "torque": W on τ
    rule: str                 # joint, absolute, inertia, torque, weight, torque_weight
    label: str
    python: str               # solve_<id>
    matlab: str               # <stem>_<id>
    weight: sp.Matrix | None  # a custom weight, in the code's local names
    parameters: tuple[Parameter, ...]  # those the custom weight reads

    @property
    def row(self) -> str:
        return f"{self.letter} ({self.id})"


@dataclass(frozen=True)
class Plan:
    names: Names
    name: str
    title: str
    source: str
    sha256: str
    code_version: str
    n: int
    parameters: tuple[Parameter, ...]
    q: tuple[sp.Expr, ...]            # the assignment's state, exact
    qd: tuple[sp.Expr, ...]
    pdd: tuple[sp.Expr, ...] | None   # None where p̈ depends on a parameter without a value
    routines: tuple[Routine, ...]     # in the order of names.MODEL
    costs: tuple[CostPlan, ...]
    rows: int = 2                     # of the task: p̈ and λ (2 planar, 3 spatial)
    prismatic: tuple[str, ...] = ()   # the variables of prismatic joints (q3)
    arm: tuple[str, ...] = ()         # what a spatial arm is, sentence by sentence (ASCII)

    @property
    def point(self) -> str:
        """What the task moves: the tip of a planar arm, the tool point of a spatial one."""
        return "tool point" if self.arm else "tip"

    def title_of(self, name: str, titles: dict[str, str] = TITLES) -> str:
        return titles[name].format(point=self.point)

    def units(self, key: str) -> str:
        """The unit of M, C, g, J, Jdot_qd, p or q, qd, qdd, tau, and where a prismatic joint
        changes it: "N m (N for q3)"."""
        unit = UNITS[key]
        if not self.prismatic or key not in PRISMATIC_UNITS:
            return unit
        which = " and ".join(self.prismatic)
        one, *both = PRISMATIC_UNITS[key]
        if key in ("M", "C"):
            return (f"{unit}; {one} in the row or column of {which}"
                    + (f", {both[0]} where two of them cross" if len(self.prismatic) > 1
                       else f", {both[0]} in both"))
        if key == "J":
            return f"{unit}; {one} in the column of {which}"
        return f"{unit}; {one} for {which}"

    @property
    def missing(self) -> tuple[str, ...]:
        """Parameters without a value, which every call must pass."""
        return tuple(p.name for p in self.parameters if p.value is None)


def plan(assignment: Assignment, model: Model, *, code_version: str, source: str) -> Plan:
    """Everything the printers need, from the assignment and its symbolic model."""
    a = assignment
    try:
        named = _names(a.name, [c.id for c in a.costs])
    except NameClash as exc:
        raise a.fail(exc.key, str(exc), accepted=exc.accepted) from None
    parameters = tuple(_parameters(a))
    local = {a.parameters[p.name].symbol: sp.Symbol(p.local) for p in parameters}
    routines = tuple(christoffel(model.M, model, parameters, local)
                     if name == "C" and size(model.C) > CHRISTOFFEL_TERMS else
                     routine(name, getattr(model, name), model, parameters, local)
                     for name in MODEL)
    letters = cost_letters([c.id for c in a.costs])
    costs = tuple(_cost(c, letters[c.id], named, parameters, local) for c in a.costs)
    pdd = tuple(sp.sympify(e).xreplace(a.values) for e in a.pdd)
    spatial = isinstance(a.robot, Chain)
    return Plan(names=named, name=a.name, title=a.title, source=source, sha256=a.sha256,
                code_version=code_version, n=model.dof, parameters=parameters, q=a.q, qd=a.qd,
                pdd=None if any(e.free_symbols for e in pdd) else pdd, routines=routines,
                costs=costs, rows=model.J.rows,
                prismatic=tuple(f"q{i + 1}" for i, j in enumerate(a.robot.joints)
                                if not j.revolute) if spatial else (),
                arm=tuple(describe(a.robot)) if spatial else ())


CONVENTIONS = {
    "standard": "a standard Denavit-Hartenberg table (Spong, Siciliano: joint i turns about or "
                "slides along z_(i-1), frame i at the far end of link i)",
    "modified": "a modified Denavit-Hartenberg table (Craig: joint i turns about or slides "
                "along z_i, a and alpha on its row those of the link before it)",
    "urdf": "the serial chain of a URDF file (each joint placed by its origins, x y z then "
            "roll pitch yaw, and turning about or sliding along its axis)",
}


def describe(chain: Chain):
    """The sentences that say what a spatial arm is: its joints, gravity, tool point, and each
    joint's row and link, as the assignment gives them (ASCII, for both languages' files)."""
    text = lambda e: sp.sstr(sp.sympify(e))  # noqa: E731
    vector = lambda v: "(" + ", ".join(text(x) for x in v) + ")"  # noqa: E731
    n = chain.dof
    yield (f"A spatial serial arm of {n} joints ({', '.join(j.type for j in chain.joints)}), "
           f"given as {CONVENTIONS[chain.convention]}; gravity {vector(chain.gravity)} in the "
           f"base frame; the tool point {vector(chain.tool)} in frame {n}.")
    for i, j in enumerate(chain.joints, 1):
        q = f"q{i}"
        if chain.convention == "urdf":
            placed = "; ".join(f"xyz {vector(o[:3])} rpy {vector(o[3:])}" for o in j.origins)
            row = (f"placed by {placed or 'no origin'}, "
                   f"{'turning about' if j.revolute else 'sliding along'} {vector(j.axis)} by {q}")
        else:
            theta = text(j.theta + sp.Symbol(q)) if j.revolute else text(j.theta)
            d = text(j.d) if j.revolute else text(j.d + sp.Symbol(q))
            row = f"a = {text(j.a)}, alpha = {text(j.alpha)}, d = {d}, theta = {theta}"
        inertia = "[" + ", ".join(vector(j.inertia.row(k)) for k in range(3)) + "]"
        yield (f"Joint {i} ({j.type}): {row}; link {i}: mass {text(j.mass)}, centre of mass "
               f"{vector(j.com)} and inertia {inertia} about it, in frame {i}.")


def _parameters(a: Assignment):
    used: set[str] = set()
    for name, p in a.parameters.items():
        local = name
        while (local in OWN or local in MATLAB_RESERVED or local in PYTHON_RESERVED
               or OWN_PATTERN.match(local) or local in used):
            local += "_"
        used.add(local)
        yield Parameter(name, local, p.value, p.unit, p.description)


def _cost(c: Cost, letter: str, named: Names, parameters, local) -> CostPlan:
    python, matlab = named.solvers[c.id]
    weight = None if c.weight is None else c.weight.xreplace(local)
    reads = set() if weight is None else {s.name for s in weight.free_symbols}
    return CostPlan(id=c.id, letter=letter, kind=c.kind,
                    rule=c.rule, label=c.label, python=python, matlab=matlab, weight=weight,
                    parameters=tuple(p for p in parameters if p.local in reads))


# --- one routine ---------------------------------------------------------------------------

def routine(name: str, matrix: sp.Matrix, model: Model, parameters: tuple[Parameter, ...],
            local: dict[sp.Symbol, sp.Symbol]) -> Routine:
    """`matrix` as steps and entries: trigonometric names, then sympy.cse, then entries."""
    parameters, local = _own_locals(name, parameters, local)
    rows, cols = matrix.shape
    # structurally (M is built symmetric); a symmetry missed only costs the mirrored names
    symmetric = rows == cols and all(matrix[i, j] == matrix[j, i]
                                     for i in range(rows) for j in range(i))
    wide = model.dof > 9  # M1_10 rather than M110
    entry_name = (lambda i, j: f"{name}{i + 1}" if cols == 1 else  # noqa: E731
                  f"{name}{i + 1}_{j + 1}" if wide else f"{name}{i + 1}{j + 1}")
    kept = [(i, j) for i in range(rows) for j in range(cols)
            if matrix[i, j] != 0 and not (symmetric and j < i)]
    exprs = [matrix[i, j].xreplace(local) for i, j in kept]
    trig = _trigonometric(exprs, model.q, wide)
    exprs = [e.xreplace({f: s for f, (s, _) in trig.items()}) for e in exprs]
    temporaries, reduced = _cse(exprs)
    # each sine or cosine where it is first needed: those the expressions read, in order
    reads = set().union(*(e.free_symbols for _, e in temporaries), *(e.free_symbols
                                                                    for e in reduced))
    trig_steps = [(s.name, f) for f, (s, order) in sorted(trig.items(), key=lambda t: t[1][1])
                  if s in reads]
    steps = tuple(trig_steps + [(s.name, e) for s, e in temporaries])
    names_of = {ij: entry_name(*ij) for ij in kept}
    entries = tuple(tuple(names_of.get((i, j)) or (names_of.get((j, i)) if symmetric else None)
                          for j in range(cols)) for i in range(rows))
    values = tuple((names_of[ij], e) for ij, e in zip(kept, reduced))
    return _routine(name, model.dof, parameters, steps, entries, values, symmetric)


def _own_locals(name: str, parameters: tuple[Parameter, ...], local: dict[sp.Symbol, sp.Symbol]):
    """The parameters and their locals in the routine `name`: a parameter named like the
    function's result (gravity g in g) is read into g_ there."""
    if any(p.local == name for p in parameters):
        other = name + "_"
        while any(p.local == other for p in parameters):
            other += "_"
        parameters = tuple(dataclasses.replace(p, local=other) if p.local == name else p
                           for p in parameters)
        local = {s: sp.Symbol(other) if t.name == name else t for s, t in local.items()}
    return parameters, local


def _routine(name: str, n: int, parameters, steps, entries, values, symmetric) -> Routine:
    """The Routine of these steps and entries, with the parameters and joints they read."""
    read = set().union(*(e.free_symbols for _, e in steps), *(e.free_symbols for _, e in values))
    read_names = {s.name for s in read}
    inputs = MODEL[name]
    joints = {x: tuple(f"{x}{i + 1}" if f"{x}{i + 1}" in read_names else None
                       for i in range(n)) for x in inputs}
    rows, cols = len(entries), len(entries[0])
    return Routine(name=name, inputs=inputs, shape=(rows, cols),
                   parameters=tuple(p for p in parameters if p.local in read_names),
                   joints=joints, steps=steps, entries=entries, values=values,
                   symmetric=symmetric)


def size(matrix: sp.Matrix) -> int:
    """The terms of a matrix's entries in all (of each entry's top-level sum)."""
    return sum(len(sp.Add.make_args(e)) for e in matrix)


# --- C from the Christoffel symbols of M --------------------------------------------------------

def christoffel(M: sp.Matrix, model: Model, parameters: tuple[Parameter, ...],
                local: dict[sp.Symbol, sp.Symbol]) -> Routine:
    """The routine C of a large model from its inertia matrix M, exactly as the model defines C:

        C_kj = Σ_i Γ_ijk q̇_i,  Γ_ijk = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k).

    M's upper triangle goes through sympy.cse as in `routine`; its steps are differentiated
    by the chain rule, step by step (each step's derivative ∂x/∂q_i a step of its own, where x
    depends on q_i at all), which gives ∂M_kj/∂q_i as steps dM<kj>_<i> at a few times M's
    cost; C's entries are then short sums of those times q̇_i."""
    parameters, local = _own_locals("C", parameters, local)
    n = model.dof
    wide = n > 9
    label = (lambda k, j: f"{k + 1}_{j + 1}") if wide else (lambda k, j: f"{k + 1}{j + 1}")
    upper = [(k, j) for k in range(n) for j in range(k, n) if M[k, j] != 0]
    exprs = [M[k, j].xreplace(local) for k, j in upper]
    trig = _trigonometric(exprs, model.q, wide)
    trig |= _trigonometric([_partner(f) for f in trig], model.q, wide)  # -s1 = ∂c1/∂q1
    function = {f: s for f, (s, _) in trig.items()}
    exprs = [e.xreplace(function) for e in exprs]
    temporaries, reduced = _cse(exprs)
    trig_steps = [(s, f) for f, (s, _) in sorted(trig.items(), key=lambda t: t[1][1])]
    taken = ({s for s, _ in temporaries} | {s for s, _ in trig_steps}
             | set().union(*(e.free_symbols for e in exprs)))
    fresh = sp.numbered_symbols("x", exclude=taken)
    index = {x: i for i, x in enumerate(model.q)}
    depends: dict[sp.Symbol, frozenset] = {}  # a step -> the joints its value depends on
    derivative: dict[tuple[sp.Symbol, int], sp.Expr] = {}  # (step, i) -> its ∂/∂q_i

    def d(e: sp.Expr, i: int) -> sp.Expr:
        """∂e/∂q_i by the chain rule through the steps e reads."""
        return _derivative(e, model.q[i], lambda x: derivative.get((x, i), sp.S.Zero)
                           ).xreplace(function)

    def joints(e: sp.Expr) -> frozenset:
        return frozenset().union(*(depends.get(x, ()) for x in e.free_symbols),
                                 (index[x] for x in e.free_symbols if x in index))

    program: list[tuple[sp.Symbol, sp.Expr]] = []
    made = {x for x, _ in temporaries}  # the temporaries, M's and their derivatives
    for x, e in (*trig_steps, *temporaries):
        program.append((x, e))
        depends[x] = joints(e)
        for i in sorted(depends[x]):
            dx = d(e, i)
            if dx == 0:
                continue
            if _plain(dx):  # -s1, 2*x3: read as what it is
                derivative[x, i] = dx
            else:
                derivative[x, i] = name = next(fresh)
                made.add(name)
                program.append((name, dx))
    dM = {}  # (k, j, i) -> ∂M_kj/∂q_i, k <= j
    for (k, j), e in zip(upper, reduced):
        for i in sorted(joints(e)):
            dx = d(e, i)
            if dx != 0:
                dM[k, j, i] = name = sp.Symbol(f"dM{label(k, j)}_{i + 1}")
                program.append((name, dx))
    at = lambda k, j, i: dM.get((min(k, j), max(k, j), i), sp.S.Zero)  # noqa: E731
    qd = model.qd
    C = {(k, j): sp.Add(*(christoffel_symbol(at, i, j, k) * qd[i] for i in range(n)))
         for k in range(n) for j in range(n)}
    names_of = {kj: f"C{label(*kj)}" for kj, e in C.items() if e != 0}
    entries = tuple(tuple(names_of.get((k, j)) for j in range(n)) for k in range(n))
    values = tuple((names_of[kj], C[kj]) for kj in sorted(names_of))
    steps = _needed(program, [e for _, e in values])
    # renumber the temporaries x0, x1, … in order
    numbered = sp.numbered_symbols("x", exclude=taken - made)
    rename = {x: next(numbered) for x, _ in steps if x in made}
    steps = tuple((rename.get(x, x).name, e.xreplace(rename)) for x, e in steps)
    values = tuple((name, e.xreplace(rename)) for name, e in values)
    return _routine("C", n, parameters, steps, entries, values, False)


def _derivative(e: sp.Expr, q: sp.Symbol, of) -> sp.Expr:
    """∂e/∂q, `of(x)` the derivative of a symbol x other than q: the product rule through sums,
    products and integer powers (the entries and steps of M are polynomials in the steps),
    sympy's diff for anything else (a sine or cosine left to cse)."""
    if e == q:
        return sp.S.One
    if e.is_Symbol:
        return of(e)
    if e.is_Number:
        return sp.S.Zero
    if e.is_Add:
        return sp.Add(*(_derivative(a, q, of) for a in e.args))
    if e.is_Mul:
        factors = e.args
        terms = []
        for k, f in enumerate(factors):
            df = _derivative(f, q, of)
            if df != 0:
                terms.append(sp.Mul(*factors[:k], df, *factors[k + 1:]))
        return sp.Add(*terms)
    if e.is_Pow and e.exp.is_Integer:
        db = _derivative(e.base, q, of)
        return e.exp * e.base ** (e.exp - 1) * db if db != 0 else sp.S.Zero
    return e.diff(q) + sp.Add(*(e.diff(x) * of(x) for x in e.free_symbols if x != q))


def christoffel_symbol(dM, i: int, j: int, k: int) -> sp.Expr:
    """Γ_ijk = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k), dM(k, j, i) = ∂M_kj/∂q_i."""
    return (dM(k, j, i) + dM(k, i, j) - dM(i, j, k)) / 2


def _partner(f: sp.Expr) -> sp.Expr:
    """sin of cos's argument, cos of sin's."""
    return (sp.sin if isinstance(f, sp.cos) else sp.cos)(f.args[0])


def _plain(e: sp.Expr) -> bool:
    """A symbol, a number, or a number times a symbol."""
    if e.is_Atom:
        return True
    c, rest = e.as_coeff_Mul()
    return c.is_Number and rest.is_Atom


def _needed(program, outputs) -> list[tuple[sp.Symbol, sp.Expr]]:
    """The steps of `program` that `outputs` read, directly or through other steps, in order."""
    wanted = set().union(*(e.free_symbols for e in outputs))
    kept = []
    for x, e in reversed(program):
        if x in wanted:
            kept.append((x, e))
            wanted |= e.free_symbols
    return kept[::-1]


def _trigonometric(exprs, q, wide: bool) -> dict[sp.Expr, tuple[sp.Symbol, tuple]]:
    """cos and sin of a sum of consecutive joint angles q_a + … + q_b, named c<a…b>, s<a…b>
    (c1_2_10 past nine joints), with their order of appearance in the code."""
    index = {s: i for i, s in enumerate(q)}
    found = {}
    for e in exprs:
        for f in e.atoms(sp.cos, sp.sin):
            joints = sorted(index.get(t, -1) for t in sp.Add.make_args(f.args[0]))
            if -1 in joints or joints != list(range(joints[0], joints[-1] + 1)):
                continue  # not a partial sum of joint angles: left to cse
            digits = ("_" if wide else "").join(str(i + 1) for i in joints)
            kind = "c" if isinstance(f, sp.cos) else "s"
            found[f] = (sp.Symbol(f"{kind}{digits}"), (len(joints), joints[0], kind == "s"))
    return found


def _cse(exprs: list[sp.Expr]) -> tuple[list[tuple[sp.Symbol, sp.Expr]], list[sp.Expr]]:
    """sympy.cse, then each temporary put back where naming it does not pay: a temporary used
    once, or one that saves no more than two operations in all (3*x0, l/2), reads worse as a
    name than as what it is. The first such temporary goes back, then the first of those left,
    until none is; each step recounts only the expressions it changes (a seven-joint arm's C
    has thousands of temporaries, and recounting them all at every step takes hours)."""
    taken = set().union(*(e.free_symbols for e in exprs)) if exprs else set()
    symbols = sp.numbered_symbols("x", exclude=taken)
    temporaries, reduced = sp.cse(exprs, symbols=symbols, order="canonical")
    if len(temporaries) > PUT_BACK_TEMPORARIES:
        return _put_back_once(temporaries, reduced, taken)
    order = [s for s, _ in temporaries]
    index = {s: k for k, s in enumerate(order)}
    # every expression by its key: a temporary, or the position of an entry
    value: dict = {s: e for s, e in temporaries} | dict(enumerate(reduced))
    counts = {key: _occurrences(e, index) for key, e in value.items()}
    uses: Counter = Counter()
    where: dict = {s: set() for s in order}  # temporary -> the keys of the expressions it is in
    for key, c in counts.items():
        uses.update(c)
        for t in c:
            where[t].add(key)
    ops: dict = {}  # count_ops of a temporary's expression, while it stays the same

    def back(s) -> bool:
        if uses[s] <= 1:
            return True
        if s not in ops:
            ops[s] = sp.count_ops(value[s])
        return ops[s] * (uses[s] - 1) <= 2

    candidates = [k for k, s in enumerate(order) if back(s)]
    while candidates:
        s = order[heapq.heappop(candidates)]
        if s not in value or not back(s):
            continue  # put back already, or no longer worth it
        e = value.pop(s)
        own = counts.pop(s)
        uses.subtract(own)
        for t in own:
            where[t].discard(s)
        changed = set(own)
        for key in where.pop(s):
            value[key] = value[key].xreplace({s: e})
            old, new = counts[key], _occurrences(value[key], index)
            uses.subtract(old)
            uses.update(new)
            for t in old.keys() - new.keys() - {s}:
                where[t].discard(key)
            for t in new.keys() - old.keys():
                where[t].add(key)
            counts[key] = new
            changed |= old.keys() | new.keys()
            if key in index:  # a temporary: its own count_ops changed
                ops.pop(key, None)
                changed.add(key)
        for t in changed:
            if t in value and back(t):
                heapq.heappush(candidates, index[t])
    kept = [s for s in order if s in value]
    # renumber what is left x0, x1, … in order
    fresh = sp.numbered_symbols("x", exclude=taken)
    rename = {s: next(fresh) for s in kept}
    return ([(rename[s], value[s].xreplace(rename)) for s in kept],
            [value[i].xreplace(rename) for i in range(len(reduced))])


def _put_back_once(temporaries, reduced, taken):
    """The put-back of `_cse` in one pass, for thousands of temporaries: those used once, or
    saving no more than two operations in all, counted on cse's own result, go back where they
    are used (which does not change how often the others are used: a temporary used once
    moves its uses into its one user)."""
    index = {s: k for k, s in enumerate(s for s, _ in temporaries)}
    uses: Counter = Counter()
    for e in (*(e for _, e in temporaries), *reduced):
        uses.update(_occurrences(e, index))
    back: dict = {}
    kept = []
    for s, e in temporaries:
        e = e.xreplace(back) if back else e
        if uses[s] <= 1 or sp.count_ops(e) * (uses[s] - 1) <= 2:
            back[s] = e
        else:
            kept.append((s, e))
    fresh = sp.numbered_symbols("x", exclude=taken)
    rename = {s: next(fresh) for s, _ in kept}
    return ([(rename[s], e.xreplace(rename)) for s, e in kept],
            [e.xreplace(back).xreplace(rename) for e in reduced])


def _occurrences(e: sp.Expr, temporaries) -> Counter:
    """How often each of `temporaries` occurs in e's tree."""
    return Counter(s for s in _symbols_with_multiplicity(e) if s in temporaries)


def _symbols_with_multiplicity(e: sp.Expr):
    """Every occurrence of a symbol in e's tree (cse's temporaries are symbols)."""
    if e.is_Symbol:
        yield e
        return
    for arg in e.args:
        yield from _symbols_with_multiplicity(arg)


def wrapped(name: str, expr: sp.Expr, doprint, *, indent: str, width: int, open_: str = "",
            close: str = "", continuation: str = "", end: str = "") -> list[str]:
    """The statement `name = expr`, broken at the top-level terms of expr when it is longer
    than `width`: Python wraps the sum in parentheses, MATLAB ends each line with ' ...'."""
    line = f"{indent}{name} = {doprint(expr)}{end}"
    if len(line) <= width or not expr.is_Add:
        return [line]
    terms = [doprint(t) for t in expr.as_ordered_terms()]
    lead = f"{indent}{name} = {open_}"
    pad = " " * len(lead)
    lines, current = [], lead + terms[0]
    for t in terms[1:]:
        piece = f"- {t[1:]}" if t.startswith("-") else f"+ {t}"
        if len(current) + 1 + len(piece) + len(continuation) > width:
            lines.append(current + continuation)
            current = pad + piece
        else:
            current += " " + piece
    lines.append(current + close + end)
    return lines


def ascii_text(text: str) -> str:
    """`text` in ASCII (for MATLAB files, whose encoding MATLAB guesses): accents dropped."""
    return unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode()
