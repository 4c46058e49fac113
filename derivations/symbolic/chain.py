"""The symbolic model of a spatial serial arm (spec.chain: a DH table), exact.

Derived by the Jacobians of the links (Spong, Hutchinson & Vidyasagar, ch. 7), not by
Newton–Euler, so that the numeric Newton–Euler of `checks.chain_newton_euler` checks it:

    p = the tool point of frame n (the rows the task prescribes),  J = ∂p/∂q,
    and below it the rows of J_ω = [ε_1 z_1 … ε_n z_n] the task prescribes (ω̇ = J_ω q̈ + J̇_ω q̇),  J̇q̇ = Σ_k ∂(J q̇)/∂q_k q̇_k
    c_i = o_i + R_i r_i (link i's centre of mass),  J_v,i = ∂c_i/∂q,
    J_ω,i = [ε_1 z_1 … ε_i z_i 0 …] (z_j joint j's axis, ε_j = 1 revolute, 0 prismatic)
    M = Σ_i m_i J_v,iᵀ J_v,i + J_ω,iᵀ R_i I_i R_iᵀ J_ω,i
    C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i   (Christoffel symbols)
    g = ∂V/∂q,  V = −Σ_i m_i gᵀ c_i

The algebra is done in a polynomial ring over Q, not on sympy expressions: cos q_i and sin q_i
of a revolute joint are generators c_i, s_i with s_i² = 1 − c_i² (every product is reduced
so), and so are the cosine and sine of a constant angle of the table that are not rational
(sin π/3, with sin² = 3/4; cos π/7 and sin π/7), a prismatic joint's q_i, every parameter and
any other irrational number (√2 as a length); ∂/∂q_i maps c_i to −s_i and s_i to c_i.
Products of sums of trigonometric terms multiply out there at the speed of sparse
polynomials. The entries become sympy expressions at the end, the constants put back and
multiplied out (√3·√3 = 3).
"""
from __future__ import annotations

from functools import reduce

import sympy as sp

from ..spec.chain import POSITION_ROWS, Chain, Joint
from . import canonical
from .model import Model, joint_symbols


class _Algebra:
    """The ring of a chain's entries, its relations (x² = r for the sine or cosine of an
    angle), and the derivations ∂/∂q_i."""

    def __init__(self, chain: Chain, q, qd):
        n = chain.dof
        self.revolute = [j.revolute for j in chain.joints]
        self._back: dict = {}                 # generator -> what it stands for
        self._squares: dict = {}              # generator -> r, its square
        self._angles: dict = {}               # constant angle -> (cos, sin): sympy or Dummy
        variables = []
        for i in range(n):
            if self.revolute[i]:
                c, s = sp.Dummy(f"c{i + 1}"), sp.Dummy(f"s{i + 1}")
                self._back |= {c: sp.cos(q[i]), s: sp.sin(q[i])}
                self._squares[s] = 1 - c**2
                variables += [s, c]
            else:
                variables.append(q[i])
        for joint in chain.joints:
            for angle in (joint.alpha, joint.theta, *(o[k] for o in joint.origins
                                                      for k in (3, 4, 5))):
                self._angle(sp.sympify(angle), variables)
        self._irrational: dict = {}
        for e in _constants(chain):
            for atom in sorted(_irrational_atoms(e), key=sp.default_sort_key):
                if atom not in self._irrational:
                    self._irrational[atom] = sp.Dummy("k")
                    self._back[self._irrational[atom]] = atom
        parameters = sorted(set().union(*(sp.sympify(e).free_symbols
                                          for e in _constants(chain))) - set(q), key=str)
        self.ring = sp.ring([*variables, *self._irrational.values(), *qd, *parameters],
                            sp.QQ)[0]
        gens = dict(zip(self.ring.symbols, self.ring.gens))
        self.qd = [gens[x] for x in qd]
        # the generators that stand for numbers: their products multiply out in sympy
        self._numbers = [self.ring.symbols.index(x) for x, v in self._back.items()
                         if v.is_number]
        self.c = [gens[self._dummy(sp.cos(q[i]))] if self.revolute[i] else None
                  for i in range(n)]
        self.s = [gens[self._dummy(sp.sin(q[i]))] if self.revolute[i] else None
                  for i in range(n)]
        self.slide = [None if self.revolute[i] else gens[q[i]] for i in range(n)]
        self._atoms = [self._back.get(x, x) for x in self.ring.symbols]  # cos q_i for c_i
        self._terms = canonical.Terms(self._atoms)
        self._relations = {self.ring.symbols.index(x): self.ring.from_expr(r) if r != 0 else
                           self.ring.zero for x, r in self._squares.items()}

    def _dummy(self, value):
        return next(d for d, v in self._back.items() if v == value)

    def _angle(self, angle: sp.Expr, variables: list) -> None:
        """Generators for the cosine and sine of a constant angle that are not rational."""
        if angle in self._angles:
            return
        c, s = sp.cos(angle), sp.sin(angle)
        pair = []
        for value, other, name in ((c, s, "C"), (s, c, "S")):
            if value.is_Rational:
                pair.append(value)
            else:
                x = sp.Dummy(name)
                self._back[x] = value
                variables.append(x)
                pair.append(x)
        for x, other in ((pair[0], pair[1]), (pair[1], pair[0])):
            if isinstance(x, sp.Dummy) and (other.is_Rational or x is pair[1]):
                self._squares[x] = 1 - other**2  # sin² = 1 − cos² (or cos² = 1 − sin²)
        self._angles[angle] = tuple(pair)

    def of(self, e):
        """A constant of the table as a ring element."""
        e = sp.sympify(e)
        if e == 0:
            return self.ring.zero
        e = e.xreplace({sp.cos(a): cs[0] for a, cs in self._angles.items()} |
                       {sp.sin(a): cs[1] for a, cs in self._angles.items()})
        return self.ring.from_expr(e.xreplace(self._irrational))

    def angle(self, angle):
        c, s = self._angles[sp.sympify(angle)]
        return self.of(c), self.of(s)

    def reduced(self, p):
        """p with the square of every generator that has a relation replaced."""
        index = self._relations
        if all(m[k] < 2 for m in p.itermonoms() for k in index):
            return p
        out = self.ring.zero
        for monom, coeff in p.iterterms():
            powers = list(monom)
            factor = self.ring.one
            for k, square in index.items():
                if powers[k] >= 2:
                    factor *= square**(powers[k] // 2)
                    powers[k] %= 2
            out += self.ring({tuple(powers): coeff}) * factor
        return self.reduced(out)  # a relation may bring another's square (cos² in 1 − cos²)

    def diff(self, p, i: int):
        """∂p/∂q_i."""
        if not self.revolute[i]:
            return p.diff(self.slide[i])
        return self.reduced(p.diff(self.s[i]) * self.c[i] - p.diff(self.c[i]) * self.s[i])

    def expr(self, p) -> sp.Expr:
        if any(m[k] for m in p.itermonoms() for k in self._numbers):
            # √3·√3 = 3, and the terms it makes alike collected
            return sp.expand(p.as_expr(*self._atoms))
        return self._terms.expr(p)  # as p.as_expr(*atoms) makes it, faster


def _constants(chain: Chain) -> list[sp.Expr]:
    """What the table holds besides its angles."""
    out = [*chain.gravity, *chain.tool]
    for j in chain.joints:
        out += [j.a, j.d, j.mass, *j.com, *j.inertia, *j.axis,
                *(o[k] for o in j.origins for k in (0, 1, 2))]
    return [sp.sympify(e) for e in out]


def _irrational_atoms(e: sp.Expr) -> set[sp.Expr]:
    """The irrational numbers that e's sums and products are made of (√2, π, cos(1/2))."""
    if e.is_Rational or e.is_Symbol:
        return set()
    if e.is_number and not (e.is_Add or e.is_Mul):
        return {e}
    return set().union(*(_irrational_atoms(a) for a in e.args))


def _matmul(A, B, algebra: _Algebra):
    return [[algebra.reduced(sum((A[i][k] * B[k][j] for k in range(len(B))), algebra.ring.zero))
             for j in range(len(B[0]))] for i in range(len(A))]


def _rotation(algebra: _Algebra, axis: int, angle) -> list:
    """Rot about the frame's x, y or z axis by a constant angle, 4x4."""
    c, s = algebra.angle(angle)
    zero, one = algebra.ring.zero, algebra.ring.one
    T = [[one if r == k else zero for k in range(4)] for r in range(4)]
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    T[i][i], T[i][j], T[j][i], T[j][j] = c, -s, s, c
    return T


def _urdf_transform(algebra: _Algebra, joint: Joint, i: int):
    """Trans(xyz) Rot_z(yaw) Rot_y(pitch) Rot_x(roll), then the joint's motion by q_i about
    or along its unit axis u: R = c I + (1 − c) u uᵀ + s [u]× (Rodrigues), or Trans(q_i u)."""
    R, zero, one = algebra.of, algebra.ring.zero, algebra.ring.one
    steps = []
    for x, y, z, roll, pitch, yaw in joint.origins:
        place = [[one if r == k else zero for k in range(4)] for r in range(4)]
        for r, v in enumerate((x, y, z)):
            place[r][3] = R(v)
        steps += [place, _rotation(algebra, 2, yaw), _rotation(algebra, 1, pitch),
                  _rotation(algebra, 0, roll)]
    u = [R(v) for v in joint.axis]
    motion = [[one if r == k else zero for k in range(4)] for r in range(4)]
    if joint.revolute:
        c, s_ = algebra.c[i], algebra.s[i]
        cross = [[zero, -u[2], u[1]], [u[2], zero, -u[0]], [-u[1], u[0], zero]]
        for r in range(3):
            for k in range(3):
                motion[r][k] = algebra.reduced((one - c) * u[r] * u[k] + s_ * cross[r][k]
                                               + (c if r == k else zero))
    else:
        for r in range(3):
            motion[r][3] = algebra.slide[i] * u[r]
    return reduce(lambda A, B: _matmul(A, B, algebra), [*steps, motion])


def _transform(algebra: _Algebra, joint: Joint, i: int, convention: str):
    """ⁱ⁻¹Tᵢ as 4x4 ring elements."""
    if convention == "urdf":
        return _urdf_transform(algebra, joint, i)
    R = algebra.of
    c0, s0 = algebra.angle(joint.theta)
    if joint.revolute:  # cos(θ0 + q) and sin(θ0 + q) by the angle sum
        ct = algebra.reduced(c0 * algebra.c[i] - s0 * algebra.s[i])
        st = algebra.reduced(s0 * algebra.c[i] + c0 * algebra.s[i])
        d = R(joint.d)
    else:
        ct, st = c0, s0
        d = R(joint.d) + algebra.slide[i]
    (ca, sa), a = algebra.angle(joint.alpha), R(joint.a)
    zero, one = algebra.ring.zero, algebra.ring.one
    rot_z = [[ct, -st, zero, zero], [st, ct, zero, zero], [zero, zero, one, zero],
             [zero, zero, zero, one]]
    rot_x = [[one, zero, zero, zero], [zero, ca, -sa, zero], [zero, sa, ca, zero],
             [zero, zero, zero, one]]

    def move(axis, length):
        T = [[one if r == k else zero for k in range(4)] for r in range(4)]
        T[axis][3] = length
        return T
    steps = ([rot_z, move(2, d), move(0, a), rot_x] if convention == "standard" else
             [rot_x, move(0, a), rot_z, move(2, d)])
    return reduce(lambda A, B: _matmul(A, B, algebra), steps)


def _frames(A: _Algebra, chain: Chain) -> list:
    """⁰Tᵢ for i = 0 … n, 4x4 ring elements."""
    T = [[[A.ring.one if r == k else A.ring.zero for k in range(4)] for r in range(4)]]
    for i, joint in enumerate(chain.joints):
        T.append(_matmul(T[-1], _transform(A, joint, i, chain.convention), A))
    return T


def _point(A: _Algebra, frame, local) -> list:
    """frame's origin + its rotation times `local` (ring elements)."""
    return [A.reduced(frame[r][3] + sum((frame[r][c] * local[c] for c in range(3)), A.ring.zero))
            for r in range(3)]


def points(chain: Chain) -> dict[str, list[list[sp.Expr]]]:
    """Where the arm's parts are, in the base frame, as functions of q: `path` the corners of
    the links from the base to the tool point (an offset d or a then the next frame: a DH row
    moves along one axis and then the other), `joints` each joint's place, `coms` each link's
    centre of mass, for the arm's figure."""
    n = chain.dof
    q, qd = joint_symbols(n)
    A = _Algebra(chain, q, qd)
    R = A.of
    T = _frames(A, chain)
    path = [_point(A, T[0], [A.ring.zero] * 3)]
    for i, joint in enumerate(chain.joints):
        if chain.convention != "urdf":
            # standard: along z_{i-1} by d_i first; modified: along x_{i-1} by a_{i-1} first
            d = R(joint.d) + (A.ring.zero if joint.revolute else A.slide[i])
            first = [A.ring.zero, A.ring.zero, d] if chain.convention == "standard" else \
                [R(joint.a), A.ring.zero, A.ring.zero]
            path.append(_point(A, T[i], first))
        path.append(_point(A, T[i + 1], [A.ring.zero] * 3))
    path.append(_point(A, T[n], [R(x) for x in chain.tool]))
    # joint i turns or slides about z_{i-1} (standard) or z_i (modified), at that frame's origin
    at = 0 if chain.convention == "standard" else 1
    joints = [_point(A, T[i + at], [A.ring.zero] * 3) for i in range(n)]
    coms = [_point(A, T[i + 1], [R(x) for x in j.com]) for i, j in enumerate(chain.joints)]
    return {key: [[A.expr(x) for x in p] for p in value]
            for key, value in (("path", path), ("joints", joints), ("coms", coms))}


def derive(chain: Chain) -> Model:
    n = chain.dof
    q, qd = joint_symbols(n)
    A = _Algebra(chain, q, qd)
    R, zero = A.of, A.ring.zero
    T = _frames(A, chain)
    k = 0 if chain.convention == "standard" else 1
    if chain.convention == "urdf":  # the axis u_i in frame i, turned into the base frame
        axes = [[A.reduced(sum((T[i + 1][r][c] * R(chain.joints[i].axis[c]) for c in range(3)),
                               zero)) for r in range(3)] for i in range(n)]
    else:
        axes = [[T[i + k][r][2] for r in range(3)] for i in range(n)]

    def jacobian(vector):
        return [[A.diff(x, j) for j in range(n)] for x in vector]
    gravity = [R(x) for x in chain.gravity]
    M = [[zero] * n for _ in range(n)]
    potential = zero
    for i, joint in enumerate(chain.joints):
        frame = T[i + 1]
        c = _point(A, frame, [R(x) for x in joint.com])
        Jv = jacobian(c)
        Jw = [[axes[j][r] if j <= i and A.revolute[j] else zero for j in range(n)]
              for r in range(3)]
        rot = [[frame[r][cc] for cc in range(3)] for r in range(3)]
        inertia = [[R(joint.inertia[r, cc]) for cc in range(3)] for r in range(3)]
        world = _matmul(_matmul(rot, inertia, A), [list(x) for x in zip(*rot)], A)  # R I Rᵀ
        Iw_Jw = _matmul(world, Jw, A)
        m = R(joint.mass)
        for a in range(n):
            for b in range(a, n):
                entry = sum((m * Jv[r][a] * Jv[r][b] + Jw[r][a] * Iw_Jw[r][b]
                             for r in range(3)), zero)
                M[a][b] = M[a][b] + A.reduced(entry)
        potential -= sum((m * gravity[r] * c[r] for r in range(3)), zero)
    for a in range(n):
        for b in range(a):
            M[a][b] = M[b][a]
    dM = [[[A.diff(M[a][b], i) for b in range(n)] for a in range(n)] for i in range(n)]
    point = _point(A, T[n], [R(x) for x in chain.tool])
    tool = [point[r] for r in chain.rows if r < POSITION_ROWS]
    # below ∂p/∂q, the rows of J_ω (ω = J_ω q̇, frame n's angular velocity) the task names
    J = jacobian(tool) + [[axes[j][r - POSITION_ROWS] if A.revolute[j] else zero
                           for j in range(n)] for r in chain.rows if r >= POSITION_ROWS]
    ex = A.expr
    # J̇q̇ = Σ_k Σ_j ∂J_rj/∂q_k q̇_j q̇_k, and C_kj = Σ_i Γ_kji q̇_i (Christoffel symbols)
    Jdot_qd = [sum((A.diff(J[r][j], kk) * A.qd[j] * A.qd[kk] for j in range(n)
                    for kk in range(n)), zero) for r in range(len(J))]
    C = [[sum(((dM[i][a][b] + dM[b][a][i] - dM[a][i][b]) * A.qd[i] for i in range(n)), zero)
          * sp.QQ(1, 2) for b in range(n)] for a in range(n)]
    column = lambda xs: sp.Matrix([ex(x) for x in xs])  # noqa: E731
    grid = lambda rows: sp.Matrix([[ex(x) for x in row] for row in rows])  # noqa: E731
    return Model(q=q, qd=qd, p=column(tool), J=grid(J), Jdot_qd=column(Jdot_qd), M=grid(M),
                 C=grid(C),
                 g=sp.Matrix([ex(A.diff(potential, i)) for i in range(n)]))
