"""The layout of display math: how wide a formula is set, where a long one breaks into lines,
fractions at display size inside matrices; and `plain`, which undoes all of it.

Widths are estimated from the LaTeX, in em of the text font (Computer Modern's metrics,
rounded up), because a line must be broken before any output format sets it: the PDF, the HTML
and the LaTeX show the same lines. `publish_assets/report.typst` shrinks whatever still does
not fit, so an estimate that is short by a little costs a little size, never the margin.

What `display` may do to an equation, each undone by `plain`:

* ``\\frac`` at the top of a matrix cell becomes ``\\dfrac`` (a fraction in a matrix is set
  at script size otherwise);
* a row too long for the line is continued on the next ones, each ``\\\\ &\\quad`` and a
  piece of the sum; an equation that is not already a list of rows becomes one inside
  ``\\begin{split}``, aligned at its last ``=``;
* to break inside a term, ``\\left( … \\right)`` becomes ``\\bigl( … \\bigr)``, and a fraction
  of a sum ``\\frac{a + b}{d}`` becomes ``\\frac{1}{d} \\Bigl( a + b \\Bigr)``, or
  ``\\Bigl( d \\Bigr)^{-1} \\Bigl( a + b \\Bigr)`` when ``d`` is too wide to stand in front;
* a vector or matrix too wide for the line is shown entry by entry, ``M_{11} &= …`` (the upper
  triangle of a symmetric one), like the lists of `m.entries`: the one change `plain` leaves,
  since the verifier reads such a list as the matrix. A claim, the submission's own text,
  keeps its structure and has only its lines broken.
"""
from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field

# The line a display equation may fill, in em: the PDF's text is 41.7 em wide (A4, 2.4 cm
# margins, 11 pt) and the equation's number takes 4 em of it at the right; the HTML's column
# leaves 37 em between the numbers' margins, where Chromium's math font sets a formula up to
# a tenth wider than these estimates. Table cells have TABLE_WIDTH, padding included, for all
# columns together.
LINE = 33.0
TABLE_WIDTH = 40.0
CELL_PADDING = 1.2          # em of inset per column (report.typst: 0.6 em either side)
QUAD = 1.0
MATRIX_CELL = 0.8           # the padding of a matrix column (MathML: 0.4 em either side)
DELIMITER = 0.6             # a stretched parenthesis of \left( \right)
MATRIX_DELIMITER = 0.9      # a matrix's parenthesis, as tall as the matrix

# ----------------------------------------------------------------------------- parsing

_TOKEN = re.compile(r"""
    (?P<begin>\\begin\s*\{(?P<bname>[A-Za-z*]+)\})
  | (?P<end>\\end\s*\{[A-Za-z*]+\})
  | (?P<left>\\left\b\s*(?:\\[A-Za-z]+|\\.|.))
  | (?P<right>\\right\b\s*(?:\\[A-Za-z]+|\\.|.))
  | (?P<rowsep>\\\\)
  | (?P<cmd>\\[A-Za-z]+)
  | (?P<esc>\\.)
  | (?P<open>\{)
  | (?P<close>\})
  | (?P<space>\s+)
  | (?P<char>.)
""", re.X | re.S)

ARGS = {"frac": 2, "dfrac": 2, "tfrac": 2, "binom": 2, "sqrt": 1, "mathrm": 1, "text": 1,
        "textrm": 1, "mathit": 1, "mathbf": 1, "operatorname": 1, "boldsymbol": 1,
        "mathcal": 1, "mathscr": 1, "mathbb": 1, "dot": 1, "ddot": 1, "dddot": 1, "hat": 1,
        "bar": 1, "tilde": 1, "vec": 1, "breve": 1, "check": 1, "acute": 1, "grave": 1,
        "overline": 1, "underline": 1, "widehat": 1, "widetilde": 1, "mathrel": 1,
        "mathbin": 1, "mathop": 1, "phantom": 1, "hphantom": 1, "textbf": 1, "textit": 1}
MATRICES = frozenset({"pmatrix", "bmatrix", "Bmatrix", "vmatrix", "Vmatrix", "matrix",
                      "smallmatrix"})


@dataclass
class Node:
    """A piece of LaTeX: where it stands in the text parsed, and what it is made of."""
    kind: str                 # tok, group, cmd, delim, env
    doc: str = field(repr=False)  # the whole text parsed
    start: int
    end: int
    name: str = ""            # the token, command or environment name
    args: list = field(default_factory=list)      # cmd: nodes; delim: [open, close] texts
    items: list = field(default_factory=list)     # group, delim: nodes
    rows: list = field(default_factory=list)      # env: rows of cells of nodes

    @property
    def src(self) -> str:
        return self.doc[self.start:self.end]


def _span(nodes: list[Node]) -> str:
    """The text of consecutive sibling nodes, as written."""
    return nodes[0].doc[nodes[0].start:nodes[-1].end] if nodes else ""


class _Parser:
    def __init__(self, tex: str):
        self.tex = tex
        self.toks = [(m.lastgroup, m.group(0), m.start(), m.end(), m.group("bname"))
                     for m in _TOKEN.finditer(tex)]
        self.i = 0

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else None

    def sequence(self, stop: set[str]) -> list[Node]:
        out = []
        while self.peek() is not None and self.peek()[0] not in stop:
            node = self.node()
            if node is not None:
                out.append(node)
        return out

    def skip_space(self):
        while self.peek() is not None and self.peek()[0] == "space":
            self.i += 1

    def make(self, kind: str, start: int, **kw) -> Node:
        end = self.toks[self.i - 1][3] if self.i else start
        return Node(kind, self.tex, start, end, **kw)

    def node(self) -> Node | None:
        kind, text, start, end, bname = self.peek()
        self.i += 1
        if kind == "space":
            return None
        if kind == "open":
            items = self.sequence({"close"})
            self.i += self.peek() is not None
            return self.make("group", start, items=items)
        if kind == "left":
            items = self.sequence({"right"})
            close = self.peek()
            self.i += close is not None
            return self.make("delim", start, items=items,
                             args=[text, close[1] if close else ""])
        if kind == "begin":
            return self.environment(bname, start)
        if kind == "cmd":
            name = text[1:]
            args = []
            if name == "sqrt":
                self.skip_space()
                if self.peek() is not None and self.peek()[1] == "[":
                    while self.peek() is not None and self.peek()[1] != "]":
                        self.i += 1
                    self.i += 1
            for _ in range(ARGS.get(name, 0)):
                self.skip_space()
                if self.peek() is not None and self.peek()[0] not in ("close", "end", "right"):
                    args.append(self.node())
            return self.make("cmd", start, name=name, args=args)
        return Node("tok", self.tex, start, end, name=text)

    def environment(self, name: str, start: int) -> Node:
        if name in ("array", "alignedat"):  # the column spec or count
            self.skip_space()
            if self.peek() is not None and self.peek()[0] == "open":
                self.node()
        rows, row, cell = [], [], []
        while self.peek() is not None and self.peek()[0] != "end":
            tok = self.peek()
            if tok[0] == "rowsep":
                self.i += 1
                rows.append(row + [cell])
                row, cell = [], []
            elif tok[1] == "&":
                self.i += 1
                row.append(cell)
                cell = []
            else:
                node = self.node()
                if node is not None:
                    cell.append(node)
        rows.append(row + [cell])
        self.i += self.peek() is not None
        if rows and rows[-1] == [[]]:
            rows.pop()
        return self.make("env", start, name=name, rows=rows)


def parse(tex: str) -> list[Node]:
    """The nodes of `tex` at its top level."""
    return _Parser(tex).sequence(set())


# LaTeX longer than this is measured by its length, not parsed: CHARS_PER_LINE characters a
# line, as sympy prints sums of products of sines and cosines (215 to 250 for the entries of a
# seven-joint arm's M, J̇q̇ and g, parsed and broken into lines of LINE em).
PARSED = 200_000
CHARS_PER_LINE = 225


def _left_of_last_relation(tex: str) -> str:
    """left_side without parsing: the text before the last `=` outside braces and
    environments."""
    depth, last = 0, None
    for match in re.finditer(r"\\begin\{[^}]*\}|\\end\{[^}]*\}|\\[{}]|[{}=]", tex):
        token = match.group()
        if token == "{" or token.startswith("\\begin"):
            depth += 1
        elif token == "}" or token.startswith("\\end"):
            depth -= 1
        elif token == "=" and depth == 0:
            last = match.start()
    return tex[:last].strip() if last is not None else ""


@functools.lru_cache(maxsize=8)
def _read(tex: str) -> tuple[Node, ...]:
    """parse(tex), remembered for the measures that only read the nodes: a template asks
    too_long, left_side and lines of one equation in turn, and a seven-joint arm's C is
    megabytes of LaTeX."""
    return tuple(parse(tex))


# ----------------------------------------------------------------------------- widths

_NARROW = dict(zip("ijlft", (0.35, 0.42, 0.3, 0.5, 0.36)))
_WIDE = dict(zip("mwMW", (0.88, 0.72, 0.97, 0.94)))
_GREEK_LOWER = {"alpha": 0.64, "beta": 0.57, "gamma": 0.52, "delta": 0.45, "epsilon": 0.41,
                "varepsilon": 0.47, "zeta": 0.44, "eta": 0.5, "theta": 0.47, "vartheta": 0.59,
                "iota": 0.35, "kappa": 0.58, "lambda": 0.58, "mu": 0.6, "nu": 0.5, "xi": 0.44,
                "pi": 0.57, "rho": 0.52, "sigma": 0.57, "tau": 0.44, "upsilon": 0.54,
                "phi": 0.6, "varphi": 0.65, "chi": 0.63, "psi": 0.65, "omega": 0.62}
_GREEK_UPPER = {"Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
                "Psi", "Omega"}
_SYMBOLS = {"cdot": 0.28, "times": 0.78, "pm": 0.78, "mp": 0.78, "infty": 1.0,
            "partial": 0.57, "nabla": 0.83, "sum": 1.44, "prod": 1.28, "int": 0.56,
            "dots": 1.17, "cdots": 1.17, "ldots": 1.17, "top": 0.78, "prime": 0.28,
            "lVert": 0.5, "rVert": 0.5, "Vert": 0.5, "vert": 0.28, "lvert": 0.28,
            "rvert": 0.28, "langle": 0.39, "rangle": 0.39, "ell": 0.42, "hbar": 0.52,
            "in": 0.67, "to": 1.0, "rightarrow": 1.0, "mapsto": 1.0, "circ": 0.5,
            "{": 0.5, "}": 0.5, "|": 0.5, "%": 0.83, "$": 0.5, "#": 0.83, "&": 0.78,
            "_": 0.5}
_SPACES = {",": 0.167, ":": 0.222, ">": 0.222, ";": 0.278, "!": -0.167, " ": 0.333,
           "quad": 1.0, "qquad": 2.0, "enspace": 0.5, "thinspace": 0.167,
           "medspace": 0.222, "thickspace": 0.278, "negthinspace": -0.167}
_RELATIONS = {"=", "<", ">", "le", "ge", "leq", "geq", "ne", "neq", "approx", "equiv", "sim",
              "simeq", "propto", "coloneqq", "in", "to", "mapsto", "rightarrow", "iff",
              "implies", "Rightarrow", "subset", "subseteq"}
_BINARY = {"+", "-", "\u2212", "cdot", "times", "pm", "mp", "circ"}
_OPENERS = {"(", "[", "{", "&", ",", ";", "bigl", "Bigl", "biggl", "Biggl"}
_NAMES = {"sin", "cos", "tan", "cot", "sec", "csc", "exp", "log", "ln", "det", "arcsin",
          "arccos", "arctan", "asin", "acos", "atan", "min", "max", "sinh", "cosh", "tanh",
          "operatorname", "lim", "diag", "tr", "rank"}
_SIZES = {"big": 0.1, "Big": 0.2, "bigg": 0.3, "Bigg": 0.4}

# sizes: 0 display, 1 text, 2 script, 3 scriptscript
_SCALE = (1.0, 1.0, 0.7, 0.5)


def _smaller(style: int) -> int:
    return 2 if style < 2 else 3


def _frac_parts(style: int) -> int:
    return 1 if style == 0 else _smaller(style)


def width(tex: str, style: int = 0) -> float:
    """The width of `tex` set in display style (`style` 0; 1 text, 2 script), in em.

    >>> round(width(r"a + b"), 2), width(r"\\frac{a}{b}") < width(r"a + b")
    (2.28, True)
    """
    return _seq_width(parse(tex), style)


def _char_width(ch: str) -> float:
    if ch.isdigit() or ch in "?":
        return 0.5
    if ch in ".,;:!'":
        return 0.28
    if ch in "()":
        return 0.39
    if ch in "[]|/":
        return 0.5 if ch == "/" else 0.28
    if ch in "+-=<>\u2212*":
        return 0.78
    if ch in _NARROW:
        return _NARROW[ch]
    if ch in _WIDE:
        return _WIDE[ch]
    if ch.isupper():
        return 0.76
    if ch.isalpha():
        return 0.53
    return 0.6 if ord(ch) < 0x2e80 else 1.0


def _text_width(text: str) -> float:
    """Words in the text font (Libertinus; a Chinese character is 1 em)."""
    return sum(0.25 if ch == " " else 1.0 if ord(ch) >= 0x2e80 else
               0.5 if ch.isalnum() else _char_width(ch) for ch in text)


def cell_width(cell: str) -> float:
    """A table cell's width, in em: its words and its `$…$` math (display-size fractions, as
    report.typst and report.css set them in tables)."""
    parts = cell.split("$")
    return sum(width(part, 0) if k % 2 else _text_width(part.strip())
               for k, part in enumerate(parts))


def lines(tex: str, line: float = LINE) -> int:
    """About how many lines of the page `tex` takes once broken to fit: each entry of a vector
    or matrix on lines of its own, anything else its width over the line's.

    >>> lines(r"x = \\begin{pmatrix} a \\\\ b \\end{pmatrix}"), lines("a + b")
    (2, 1)
    """
    return sum(_entry_lines(tex, line))


def _entry_lines(tex: str, line: float = LINE) -> list[int]:
    """The lines each entry of `tex` takes (a vector's or matrix's cell, a row of an aligned
    list; the whole of anything else)."""
    if len(tex) > PARSED:  # a seven-joint arm's C: 8 MB, a minute to parse
        return [max(1, math.ceil(len(tex) / CHARS_PER_LINE * LINE / line))]
    nodes = _read(tex)
    cells = [cell for node in nodes if node.kind == "env" and node.name in MATRICES
             for row in node.rows for cell in row]
    cells += [[x for cell in row for x in cell] for node in nodes
              if node.kind == "env" and node.name in ("aligned", "split") for row in node.rows]
    if not cells:
        return [max(1, math.ceil(_seq_width(nodes, 0) / line))]
    return [max(1, math.ceil(_seq_width(cell, 0) / line)) for cell in cells]


def left_side(tex: str) -> str:
    """What stands left of the last top-level `=` of `tex` (empty without one).

    >>> left_side(r"\\ddot{q} = W^{-1} J^{\\top} \\lambda = \\begin{pmatrix} 1 \\end{pmatrix}")
    '\\\\ddot{q} = W^{-1} J^{\\\\top} \\\\lambda'
    """
    if len(tex) > PARSED:
        return _left_of_last_relation(tex)
    nodes = _read(tex)
    k = _last_relation(nodes)
    return tex[:nodes[k].start].strip() if k is not None else ""


HALF_PAGE = 14  # lines of display math: an equation with an entry longer is not printed


def too_long(tex: str | None) -> bool:
    """Whether an entry of `tex` (a vector's entry, a row of a list) would fill more than half
    a page (HALF_PAGE lines) once broken into lines: the report then says where to find the
    equation instead of printing it."""
    return isinstance(tex, str) and len(tex) > 600 and max(_entry_lines(tex)) > HALF_PAGE


def table_fits(rows: list[list[str]], room: float = TABLE_WIDTH) -> bool:
    """Whether a table whose columns take the width of their widest cell fits the text.

    >>> table_fits([["Cost", "$a$"], ["A (joint)", r"$\frac{1}{2}$"]])
    True
    """
    columns = max((len(r) for r in rows), default=0)
    widths = [max((cell_width(r[j]) for r in rows if j < len(r)), default=0.0)
              for j in range(columns)]
    return sum(widths) + CELL_PADDING * columns <= room


def _atom(node: Node) -> str:
    """What a node is to the spacing rules: op (binary operator), rel, open, or ord."""
    if node.kind == "tok":
        if node.name in ("+", "-", "\u2212", "*"):
            return "op"
        if node.name in ("=", "<", ">"):
            return "rel"
        if node.name in ("(", "[", ",", ";", "&"):
            return "open"
        return "ord"
    if node.kind == "cmd":
        if node.name in _BINARY:
            return "op"
        if node.name in _RELATIONS:
            return "rel"
        if node.name in _OPENERS:
            return "open"
    return "ord"


def _seq_width(items: list[Node], style: int) -> float:
    total, previous, i = 0.0, "open", 0
    while i < len(items):
        node = items[i]
        if node.kind == "tok" and node.name in ("^", "_"):
            # a sub- and a superscript side by side take the wider of the two
            w = _node_width(items[i + 1], _smaller(style)) if i + 1 < len(items) else 0
            j = i + 2
            if j + 1 < len(items) and items[j].kind == "tok" and items[j].name in ("^", "_") \
                    and items[j].name != node.name:
                w = max(w, _node_width(items[j + 1], _smaller(style)))
                j += 2
            total += w + 0.05
            i = j
            previous = "ord"
            continue
        kind = _atom(node)
        w = _node_width(node, style)
        if style < 2:
            if kind == "op" and previous not in ("open", "op", "rel"):
                w += 0.444  # medium spaces either side of a binary operator
            elif kind == "rel":
                w += 0.556
            elif node.kind == "tok" and node.name == ",":
                w += 0.167
        total += w
        if not (node.kind == "cmd" and node.name in _SPACES):
            previous = "ord" if kind == "op" and previous in ("open", "op", "rel") else kind
        i += 1
    return total


def _node_width(node: Node, style: int) -> float:
    s = _SCALE[style]
    if node.kind == "tok":
        if node.name == "~":
            return 0.333 * s
        if node.name.startswith("\\"):     # \, \; \{ \| ...
            key = node.name[1:]
            if key in _SPACES:
                return _SPACES[key] * s
            return _SYMBOLS.get(key, 0.5) * s
        return _char_width(node.name) * s
    if node.kind == "group":
        return _seq_width(node.items, style)
    if node.kind == "delim":
        inner = _seq_width(node.items, style)
        sides = sum(DELIMITER * s for d in node.args if d.strip() not in ("\\left.", "\\right."))
        return inner + sides
    if node.kind == "env":
        return _env_width(node, style)
    name = node.name
    if name in ("frac", "dfrac", "tfrac", "binom"):
        if len(node.args) != 2:
            return 0.6 * s
        part = 1 if name == "dfrac" else _smaller(style) if name == "tfrac" else _frac_parts(style)
        return max(_node_width(a, part) for a in node.args) + 0.24 * s
    if name == "sqrt":
        return (_node_width(node.args[0], style) if node.args else 0) + 0.85 * s
    if name in ("mathrm", "text", "textrm", "operatorname", "textbf", "textit"):
        arg = node.args[0] if node.args else None
        raw = arg.src[1:-1] if arg is not None and arg.kind == "group" else \
            (arg.src if arg is not None else "")
        if name == "mathrm" and "\\" in raw:
            return _node_width(arg, style)
        return _text_width(raw) * s + (0.17 * s if name == "operatorname" else 0)
    if name in ARGS:  # accents, fonts, \mathrel{...}: as wide as what they hold
        return _node_width(node.args[0], style) if node.args else 0.0
    if name in _SPACES:
        return _SPACES[name] * s
    if name in _GREEK_LOWER:
        return _GREEK_LOWER[name] * s
    if name in _GREEK_UPPER:
        return 0.72 * s
    if name in _NAMES:
        return (0.45 * len(name) + 0.17) * s
    if name in _SYMBOLS:
        return _SYMBOLS[name] * s
    if name in _RELATIONS:
        return 0.78 * s
    for size, extra in _SIZES.items():
        if name in (size, size + "l", size + "r", size + "m"):
            return extra * s  # the delimiter that follows is a token of its own
    if name in ("displaystyle", "textstyle", "scriptstyle", "nonumber", "label", "limits"):
        return 0.0
    return 0.6 * s


def _env_width(node: Node, style: int) -> float:
    s = _SCALE[style]
    if node.name in MATRICES:
        cell_style = 0 if style < 2 else style  # display_fractions sets them at display size
        columns = max((len(r) for r in node.rows), default=0)
        widths = [max((_seq_width(r[j], cell_style) for r in node.rows if j < len(r)),
                      default=0) for j in range(columns)]
        delims = 0 if node.name in ("matrix", "smallmatrix") else 2 * MATRIX_DELIMITER
        return sum(widths) + (MATRIX_CELL * columns + delims) * s
    # rows of alternately right- and left-aligned columns, in display style
    columns = max((len(r) for r in node.rows), default=0)
    widths = [max((_seq_width(r[j], style) for r in node.rows if j < len(r)), default=0)
              for j in range(columns)]
    gaps = 2.0 * (columns // 2 - 1) if node.name in ("aligned", "split", "alignedat") \
        and columns > 2 else 0.0
    if node.name == "cases":
        return sum(widths) + 1.0 + DELIMITER
    return sum(widths) + gaps


# ----------------------------------------------------------------------------- display

def display(tex: str, quantity: bool = True, line: float = LINE) -> str:
    """`tex` laid out as a display equation: fractions in matrices at display size; lines
    broken, and a vector or matrix too wide listed entry by entry (only for a `quantity`: a
    claim is the submission's text, shown as written but for line breaks).

    >>> display(r"x = \\begin{pmatrix} \\frac{1}{2} \\\\ 0 \\end{pmatrix}")
    'x = \\\\begin{pmatrix} \\\\dfrac{1}{2} \\\\\\\\ 0 \\\\end{pmatrix}'
    """
    tex = tex.strip()
    if width(tex) <= line:
        return display_fractions(tex)
    nodes = parse(tex)
    if len(nodes) == 1 and nodes[0].kind == "env" and nodes[0].name in ("aligned", "split"):
        return display_fractions(_break_rows(nodes[0], line))
    k = _last_relation(nodes)
    if k is None or any(n.kind == "cmd" and n.name in ("quad", "qquad") for n in nodes[:k]):
        return display_fractions(tex)  # no relation, or several equations side by side
    lhs, rhs = nodes[:k], nodes[k + 1:]
    if len(rhs) == 1 and rhs[0].kind == "env" and rhs[0].name in MATRICES:
        listed = _entry_list(_span(lhs), rhs[0]) if quantity else None
        if listed is None:
            return display_fractions(tex)
        return display_fractions(_break_rows(parse(listed)[0], line))
    split = (r"\begin{split} " + tex[:nodes[k].start].rstrip() + " &"
             + tex[nodes[k].start:] + r" \end{split}")
    return display_fractions(_break_rows(parse(split)[0], line))


def equation(tex: str, eq_id: str) -> str:
    """The templates' filter `display`: the layout of the display equation `eq_id` (a claim's
    text keeps its structure, its parentheses sized by hand stretched to what they hold)."""
    if eq_id.startswith("claims."):
        return display(stretched(tex), quantity=False)
    return display(tex)


_SIZED = re.compile(r"\\(?:big|Big|bigg|Bigg)([lr]?)\s*(\\[{}]|[()\[\]])")


def stretched(tex: str) -> str:
    r"""Parentheses sized by hand, `\bigg( … \bigg)`, as `\left( … \right)`, which grow with
    what they hold: a fixed size cuts through a tall fraction's bar. Only pairs that match,
    within one group, are changed; the formula is the same.

    >>> stretched(r"m\,\bigg(90\,g + \frac{1}{2}\bigg)")
    'm\\,\\left(90\\,g + \\frac{1}{2}\\right)'
    """
    found = list(_SIZED.finditer(tex))
    if not found:
        return tex
    stack, pairs = [], []
    for m in found:
        side, fence = m.group(1), m.group(2)
        opening = side == "l" or (not side and fence in ("(", "[", r"\{"))
        depth = _depth(tex, m.start())
        if opening:
            stack.append((m, depth))
        elif stack and stack[-1][1] == depth:
            pairs.append((stack.pop()[0], m))
        else:
            return tex  # unbalanced: left as written
    if stack:
        return tex
    out, at = [], 0
    for m in sorted((x for p in pairs for x in p), key=lambda x: x.start()):
        is_open = any(m is p[0] for p in pairs)
        out += [tex[at:m.start()], (r"\left" if is_open else r"\right") + m.group(2)]
        at = m.end()
    return "".join(out + [tex[at:]])


def _depth(tex: str, end: int) -> int:
    """The depth of braces at `end` (escaped braces not counted)."""
    depth = 0
    for i, ch in enumerate(tex[:end]):
        if ch in "{}" and (i == 0 or tex[i - 1] != "\\"):
            depth += 1 if ch == "{" else -1
    return depth


def row(tex: str | None) -> str | None:
    r"""A column vector as a transposed row, for inline math: a matrix of several rows in a
    line of text pushes the lines apart, and into the margin above a page's first line.

    >>> row(r"\begin{pmatrix} -0.2357 \\ 0.9428 \end{pmatrix}")
    '(-0.2357,\\ 0.9428)^{\\top}'
    """
    if not isinstance(tex, str):
        return tex  # none: no values to show
    nodes = parse(tex.strip())
    if len(nodes) != 1 or nodes[0].kind != "env" or nodes[0].name not in MATRICES or \
            any(len(r) != 1 for r in nodes[0].rows):
        return tex
    return "(" + ",\\ ".join(_span(r[0]) for r in nodes[0].rows) + ")^{\\top}"


def _last_relation(nodes: list[Node]) -> int | None:
    """The index of the last top-level "="."""
    for k in range(len(nodes) - 1, -1, -1):
        if nodes[k].kind == "tok" and nodes[k].name == "=":
            return k
    return None


def display_fractions(tex: str) -> str:
    r"""Every \frac at the top of a matrix cell as \dfrac: LaTeX sets a matrix's entries in
    text style, where a fraction's parts are at script size.

    >>> display_fractions(r"\begin{pmatrix} \frac{a}{2} & \sqrt{\frac{1}{2}} \end{pmatrix}")
    '\\begin{pmatrix} \\dfrac{a}{2} & \\sqrt{\\frac{1}{2}} \\end{pmatrix}'
    """
    out, pos = [], 0
    for node in sorted(_cell_fractions(parse(tex)), key=lambda n: n.start):
        out += [tex[pos:node.start], r"\dfrac"]
        pos = node.start + len(r"\frac")
    out.append(tex[pos:])
    return "".join(out)


def _cell_fractions(nodes: list[Node], in_cell: bool = False):
    """The \\frac commands at the top of a matrix cell (a fraction inside another fraction,
    a root or a script is meant to be small)."""
    for node in nodes:
        if node.kind == "cmd" and node.name == "frac" and in_cell:
            yield node
        elif node.kind == "env":
            for row in node.rows:
                for cell in row:
                    yield from _cell_fractions(cell, node.name in MATRICES)
        elif node.kind in ("group", "delim"):
            yield from _cell_fractions(node.items, in_cell)


_NAMED = re.compile(r"^(\\[A-Za-z]+\{[A-Za-z]\}|\\[A-Za-z]+|[A-Za-z])"
                    r"(?:\((?:q|q,\s*\\dot\{q\})\))?$")


def entry_symbol(lhs: str) -> str:
    r"""The name an entry of `lhs` is written with: M(q) → M, \ddot{q} → \ddot{q}; anything
    longer in parentheses: (\dot{J}\dot{q}), (W_{\tau}).

    >>> entry_symbol("M(q)"), entry_symbol(r"\ddot{q}"), entry_symbol(r"W_{\tau}")
    ('M', '\\ddot{q}', '(W_{\\tau})')
    """
    head = lhs.split("=")[0].strip()
    m = _NAMED.match(head)
    if m:
        return m.group(1)
    return "(" + re.sub(r"\((?:q|q,\s*\\dot\{q\})\)$", "", head).strip() + ")"


def _entry_list(lhs: str, matrix: Node) -> str | None:
    """`lhs = matrix` as an aligned list of entries (the upper triangle of a symmetric one)."""
    rows = [[_span(cell) for cell in row] for row in matrix.rows]
    if not rows or any(len(r) != len(rows[0]) for r in rows) or max(len(rows), len(rows[0])) > 9:
        return None  # ragged, or two-digit indices that would run together
    name = entry_symbol(lhs)
    vector = len(rows[0]) == 1
    symmetric = len(rows) == len(rows[0]) and all(
        "".join(rows[i][j].split()) == "".join(rows[j][i].split())
        for i in range(len(rows)) for j in range(i))
    lines = [f"{name}_{{{i + 1 if vector else f'{i + 1}{j + 1}'}}} &= {entry}"
             for i, row in enumerate(rows) for j, entry in enumerate(row)
             if not (symmetric and j < i)]
    return "\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}"


# ----------------------------------------------------------------------------- breaking

@dataclass
class _Piece:
    tex: str
    width: float
    breaks: bool   # a line may start with it


def _break_rows(env: Node, line: float) -> str:
    """An aligned or split environment, each row that is too long continued on the next
    lines (`\\\\ &\\quad` and the rest of its sum)."""
    left = max((_seq_width(r[0], 0) for r in env.rows if len(r) == 2), default=0.0)
    rows = []
    for row in env.rows:
        if len(row) != 2 or _seq_width(row[1], 0) <= line - left:
            rows.append(" &".join(_span(cell) for cell in row))
            continue
        lhs, rhs = row
        relation = 1 if rhs and rhs[0].kind == "tok" and rhs[0].name == "=" else 0
        room = line - left - (1.34 if relation else 0)
        lines = _fill(_pieces(rhs[relation:], room - QUAD), room, room - QUAD)
        first = f"{_span(lhs)} &{'= ' if relation else ''}{lines[0]}"
        rows.append(" \\\\\n&\\quad ".join([first, *lines[1:]]))
    return f"\\begin{{{env.name}}}\n" + " \\\\\n".join(rows) + f"\n\\end{{{env.name}}}"


def _fill(pieces: list[_Piece], first: float, rest: float) -> list[str]:
    """Pieces into lines, each as full as its room allows (greedy, like a paragraph)."""
    lines, current, used, room = [], [], 0.0, first
    for p in pieces:
        if current and p.breaks and used + p.width > room:
            lines.append(" ".join(current))
            current, used, room = [], 0.0, rest
        current.append(p.tex)
        used += p.width
    if current:
        lines.append(" ".join(current))
    return lines


def _terms(nodes: list[Node]) -> list[list[Node]]:
    """`nodes` cut before each binary + or − (the sign stays with its term)."""
    terms, current, previous = [], [], "open"
    for node in nodes:
        kind = _atom(node)
        if kind == "op" and previous not in ("open", "op", "rel") and current and \
                node.kind == "tok" and node.name in ("+", "-", "\u2212"):
            terms.append(current)
            current = []
        current.append(node)
        previous = "ord" if kind == "op" and previous in ("open", "op", "rel") else kind
    if current:
        terms.append(current)
    return terms


def _pieces(nodes: list[Node], room: float) -> list[_Piece]:
    """The pieces a sum may break between: its terms, and inside a term wider than `room`,
    the terms of a parenthesised sum or of a fraction's numerator."""
    out = []
    for term in _terms(nodes):
        w = _seq_width(term, 0) + 0.444
        out += [_Piece(_span(term), w, True)] if w <= room else _open_term(term, room)
    return out


def _holds_sum(items: list[Node]) -> bool:
    return len(_terms(items)) > 1 or any(_opens(n) for n in items)


def _opens(node: Node) -> bool:
    """Whether `node` holds a sum that a line break may go into: a parenthesis, or either
    part of a fraction."""
    if node.kind == "delim":
        return "".join(node.args[0].split()) == r"\left(" and \
            "".join(node.args[1].split()) == r"\right)" and _holds_sum(node.items)
    if node.kind == "cmd" and node.name == "frac" and len(node.args) == 2 and \
            all(a.kind == "group" for a in node.args):
        return any(_holds_sum(a.items) for a in node.args)
    return False


def _open_term(term: list[Node], room: float) -> list[_Piece]:
    r"""A term too wide for a line, opened at its widest sum: `c \left( a + b \right)` as
    `c \bigl( a + b \bigr)`; `\frac{a + b}{d}` as `\frac{1}{d} \Bigl( a + b \Bigr)`, or, when
    the denominator is itself too wide to stand in front, as
    `\Bigl( d \Bigr)^{-1} \Bigl( a + b \Bigr)`."""
    candidates = [k for k, node in enumerate(term) if _opens(node)]
    if not candidates:
        return [_Piece(_span(term), _seq_width(term, 0) + 0.444, True)]
    k = max(candidates, key=lambda k: _node_width(term[k], 0))
    node, before, after = term[k], _span(term[:k]), _span(term[k + 1:])
    if node.kind == "delim":
        return _group(before + r" \bigl(", node.items, r"\bigr) " + after, room)
    num, den = node.args
    if _node_width(den, 1) <= room / 3 or not _holds_sum(den.items):
        return _group(before + rf" \frac{{1}}{den.src} \Bigl(", num.items,
                      r"\Bigr) " + after, room)
    return (_group(before + r" \Bigl(", den.items, r"\Bigr)^{-1}", room)
            + _group(r"\Bigl(", num.items, r"\Bigr) " + after, room))


def _group(head: str, items: list[Node], tail: str, room: float) -> list[_Piece]:
    """The pieces of `items` between `head` and `tail`: the head may end a line by itself
    when it is too wide to share one, the tail stays with the last piece."""
    head, tail = head.strip(), tail.strip()
    first, *rest = _pieces(items, room - 1.0)
    if width(head) + first.width <= room:
        out = [_Piece(f"{head} {first.tex}", width(head) + first.width, True), *rest]
    else:
        out = [_Piece(head, width(head), True), _Piece(first.tex, first.width, True), *rest]
    out[-1] = _Piece(f"{out[-1].tex} {tail}", out[-1].width + width(tail), out[-1].breaks)
    return out


# ----------------------------------------------------------------------------- plain

_CONTINUED = re.compile(r"\\\\\s*&\\quad\b")
_SPLIT = re.compile(r"\\begin\{split\}(.*?)\\end\{split\}", re.S)


def plain(tex: str) -> str:
    r"""`tex` without what `display` adds, as the templates wrote it (but for spaces and for a
    matrix listed entry by entry, which stays a list).

    >>> plain(r"\begin{split} x &= a \\ &\quad + \frac{1}{2} \Bigl( b + c \Bigr) \end{split}")
    'x = a + \\frac{b + c}{2}'
    >>> plain(r"y = \Bigl( c + d \Bigr)^{-1} \Bigl( a \\ &\quad + b \Bigr)")
    'y = \\frac{a + b}{c + d}'
    """
    tex = _CONTINUED.sub(" ", tex)
    tex = _SPLIT.sub(lambda m: _unalign(m.group(1)), tex)
    tex = _unfactor(tex)
    tex = tex.replace(r"\bigl(", r"\left(").replace(r"\bigr)", r"\right)")
    tex = tex.replace(r"\dfrac", r"\frac")
    return re.sub(r"\s+", " ", tex).strip()


def _unalign(body: str) -> str:
    return body.replace("&", "", 1)


_BIG = re.compile(r"\\Bigl\(|\\Bigr\)")
_FACTOR = re.compile(r"\\frac\{1\}(?=\{)")
_INVERSE = re.compile(r"\s*\^\{-1\}\s*(?=\\Bigl\()")


def _unfactor(tex: str) -> str:
    r"""\frac{1}{d} \Bigl( n \Bigr) and \Bigl( d \Bigr)^{-1} \Bigl( n \Bigr) back to
    \frac{n}{d}, innermost first."""
    while True:
        found = _innermost_factor(tex)
        if found is None:
            return tex
        start, end, num, den = found
        tex = tex[:start] + r"\frac{" + num.strip() + "}{" + den.strip() + "}" + tex[end:]


def _innermost_factor(tex: str) -> tuple[int, int, str, str] | None:
    """The first factored fraction whose parts hold no other: (start, end, numerator,
    denominator)."""
    pairs = _big_pairs(tex)
    for open_, close in sorted(pairs.items(), key=lambda p: p[1] - p[0]):
        inner = tex[open_ + 6:close]
        if _BIG.search(inner):
            continue
        before = tex[:open_].rstrip()
        factor = list(_FACTOR.finditer(before))
        if factor:
            den_start = factor[-1].end()
            den_end = _group_end(before, den_start)
            if den_end == len(before):
                return (factor[-1].start(), close + 6, inner, before[den_start + 1:den_end - 1])
        after = _INVERSE.match(tex, close + 6)
        if after and after.end() in pairs:
            num_close = pairs[after.end()]
            numerator = tex[after.end() + 6:num_close]
            if not _BIG.search(numerator):
                return (open_, num_close + 6, numerator, inner)
    return None


def _big_pairs(tex: str) -> dict[int, int]:
    """Each \\Bigl( by its position, with the position of its \\Bigr)."""
    pairs, stack = {}, []
    for m in _BIG.finditer(tex):
        if m.group(0) == r"\Bigl(":
            stack.append(m.start())
        elif stack:
            pairs[stack.pop()] = m.start()
    return pairs


def _group_end(tex: str, start: int) -> int:
    """The end of the brace group that opens at `start`."""
    depth = 0
    k = start
    while k < len(tex):
        if tex[k] == "\\":
            k += 2
            continue
        if tex[k] == "{":
            depth += 1
        elif tex[k] == "}":
            depth -= 1
            if depth == 0:
                return k + 1
        k += 1
    return 0
