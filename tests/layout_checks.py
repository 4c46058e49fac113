"""What a reader sees of a rendered report, read back from the PDF (poppler's pdftotext and
pdftohtml), the HTML (headless Chromium) and the Markdown (pandoc's AST): the checks of
tests/test_layout.py, kept apart so that a failing report can be checked by hand:

    python tests/layout_checks.py report/homework/homework.pdf report/homework/homework.md
"""
from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

# report.typst: A4, 2.4 cm left, right and top margins, 2.6 cm bottom, the footer below.
PT_PER_CM = 72 / 2.54
PAGE = (595.2756, 841.8898)
TEXT_AREA = (2.4 * PT_PER_CM, 2.4 * PT_PER_CM, PAGE[0] - 2.4 * PT_PER_CM,
             PAGE[1] - 2.6 * PT_PER_CM)
SLACK = 1.0       # pt: what a glyph's box may stick out past the edge of its line
ASCENT = 0.5      # of a word's height: its box holds the font's ascent and descent, past
                  # the line's top and bottom edges that typst fills the text area with; a
                  # radical's or a delimiter's box is taller still, and is not counted
HANGING = 5.6     # pt: typst hangs punctuation into the margin (half an em of a Chinese one)
CAPTION = re.compile(r"^(Table|表)\s*\d+[:：]")
FIGURE_CAPTION = re.compile(r"^(Figure|图)\s*\d+[:：]")


@dataclass(frozen=True)
class Word:
    page: int
    text: str
    x0: float
    y0: float
    x1: float
    y1: float
    block: int   # pdftotext's block (a paragraph, a caption, a table cell) on its page
    line: int    # the line's index on its page, in reading order

    def __str__(self) -> str:
        return f"page {self.page}: {self.text!r} at x {self.x0:.1f}–{self.x1:.1f}, " \
               f"y {self.y0:.1f}–{self.y1:.1f}"


def words(pdf: Path) -> list[Word]:
    """Every word of the PDF with its box, from `pdftotext -bbox-layout`."""
    xhtml = subprocess.run(["pdftotext", "-bbox-layout", str(pdf), "-"], check=True,
                           capture_output=True).stdout
    ns = {"h": "http://www.w3.org/1999/xhtml"}
    root = ET.fromstring(xhtml)
    out = []
    for p, page in enumerate(root.iterfind(".//h:page", ns), 1):
        line_no = 0
        for b, block in enumerate(page.iterfind(".//h:block", ns)):
            for line in block.iterfind("h:line", ns):
                for w in line.iterfind("h:word", ns):
                    out.append(Word(p, w.text or "", *(float(w.get(k)) for k in
                                                       ("xMin", "yMin", "xMax", "yMax")),
                                    b, line_no))
                line_no += 1
    return out


def _footer(page_words: list[Word]) -> set[Word]:
    """The page's footer: its lowest line, below the text area."""
    below = [w for w in page_words if w.y0 > TEXT_AREA[3]]
    if not below:
        return set()
    top = min(w.y0 for w in below)
    return {w for w in below if abs(w.y0 - top) < 3}


def outside_text_area(all_words: list[Word]) -> list[str]:
    """Words past a margin: left, right, top, or below the text into the footer."""
    problems = []
    for page in sorted({w.page for w in all_words}):
        page_words = [w for w in all_words if w.page == page]
        footer = _footer(page_words)
        for w in page_words:
            if w in footer or not w.text.strip():
                continue
            x0, y0, x1, y1 = TEXT_AREA
            left = HANGING if _punctuation(w.text[0]) else SLACK
            right = HANGING if _punctuation(w.text[-1]) else SLACK
            ascent = ASCENT * (w.y1 - w.y0) if any(ch.isalnum() for ch in w.text) else 99
            if w.x0 < x0 - left or w.x1 > x1 + right or w.y0 < y0 - ascent or \
                    w.y1 > y1 + ascent:
                problems.append(f"outside the text area: {w}")
    return problems


def _punctuation(ch: str) -> bool:
    import unicodedata
    return unicodedata.category(ch).startswith("P") or ch == "\xad"  # a soft hyphen


def overprinted(all_words: list[Word], overlap: float = 0.3) -> list[str]:
    """Pairs of words printed over each other (a formula wider than its table column runs into
    the next one): boxes that share more than `overlap` of the smaller one's area."""
    problems = []
    for page in sorted({w.page for w in all_words}):
        ws = sorted((w for w in all_words if w.page == page and w.text.strip()
                     and w.x1 > w.x0 and w.y1 > w.y0), key=lambda w: w.x0)
        for i, a in enumerate(ws):
            for b in ws[i + 1:]:
                if b.x0 >= a.x1:
                    break
                dx = min(a.x1, b.x1) - max(a.x0, b.x0)
                dy = min(a.y1, b.y1) - max(a.y0, b.y0)
                if dx <= 0 or dy <= 0:
                    continue
                smaller = min((a.x1 - a.x0) * (a.y1 - a.y0), (b.x1 - b.x0) * (b.y1 - b.y0))
                if dx * dy > overlap * smaller and _text_like(a) and _text_like(b):
                    problems.append(f"printed over each other: {a} and {b.text!r}")
    return problems


def _text_like(w: Word) -> bool:
    """A word of letters or digits, not a stretched delimiter or an accent that sits on one."""
    return sum(ch.isalnum() for ch in w.text) >= 2


def stranded_captions(all_words: list[Word]) -> list[str]:
    """Table captions with nothing of their table under them on their page."""
    problems = []
    for page in sorted({w.page for w in all_words}):
        page_words = [w for w in all_words if w.page == page]
        footer = _footer(page_words)
        body = [w for w in page_words if w not in footer]
        lines: dict[int, list[Word]] = {}
        for w in body:
            lines.setdefault(w.line, []).append(w)
        for n, line in sorted(lines.items()):
            text = " ".join(w.text for w in line)
            if not CAPTION.match(text):
                continue
            caption = [w for w in body if w.block == line[0].block]
            bottom = max(w.y1 for w in caption)
            if not any(w.y0 > bottom for w in body if w.block != line[0].block):
                problems.append(f"page {page}: the caption {text[:40]!r} ends the page; its "
                                "table begins on the next")
    return problems


@dataclass(frozen=True)
class Fragment:
    page: int
    text: str
    bold: bool
    top: float


def fragments(pdf: Path) -> list[Fragment]:
    """Text runs in reading order with their weight, from `pdftohtml -xml`."""
    xml = subprocess.run(["pdftohtml", "-xml", "-i", "-stdout", "-q", str(pdf)], check=True,
                         capture_output=True).stdout
    root = ET.fromstring(xml)
    out = []
    for page in root.iter("page"):
        for t in page.iter("text"):
            out.append(Fragment(int(page.get("number")), "".join(t.itertext()),
                                t.find("b") is not None, float(t.get("top"))))
    return out


def hyphenated_headers(frags: list[Fragment]) -> list[str]:
    """Words of a table's header row (the bold runs under its caption) broken by a hyphen."""
    problems = []
    in_header = False
    for f in frags:
        text = f.text.strip()
        if CAPTION.match(text):
            in_header, caption = True, text
            continue
        if in_header and not f.bold and text and not _math_run(text):
            in_header = False  # the first cell of the body
        if in_header and f.bold and re.search(r"\w[-\u2010]$", text):
            problems.append(f"page {f.page}: a hyphenated word in the header of "
                            f"{caption[:30]!r}: {text!r}")
    return problems


def _math_run(text: str) -> bool:
    """A run of math glyphs (pdftohtml does not mark them bold)."""
    return all(not ch.isascii() or not ch.isalpha() for ch in text) or \
        any(0x1D400 <= ord(ch) <= 0x1D7FF for ch in text)


def check_pdf(pdf: Path) -> list[str]:
    """Every problem of one PDF: words outside the text area or over each other, stranded
    captions, hyphenated table headers."""
    ws = words(pdf)
    return (outside_text_area(ws) + overprinted(ws) + stranded_captions(ws)
            + hyphenated_headers(fragments(pdf)))


# ----------------------------------------------------------------------------- the Markdown

def ast_blocks(markdown: Path) -> list:
    import json
    from derivations.report.publish import parse_markdown
    return json.loads(parse_markdown(markdown))["blocks"]


def figures_without_caption(blocks: list) -> list[str]:
    """Images that are not a figure with a caption of their own (an image pulled into a
    paragraph is shown inline, small and unnumbered)."""
    problems = []

    def walk(node, in_figure=False):
        if isinstance(node, list):
            for x in node:
                walk(x, in_figure)
        elif isinstance(node, dict):
            t = node.get("t")
            if t == "Figure":
                caption = node["c"][1]
                if not _plain_text(caption).strip():
                    problems.append(f"a figure without a caption: {_images(node)}")
                walk(node["c"][2], True)
                return
            if t == "Image" and not in_figure:
                problems.append(f"an image outside a figure (no caption, no number): "
                                f"{node['c'][2][0]}")
            for v in node.values():
                if isinstance(v, (list, dict)):
                    walk(v, in_figure)
    walk(blocks)
    return problems


def _plain_text(node) -> str:
    if isinstance(node, list):
        return "".join(_plain_text(x) for x in node)
    if isinstance(node, dict):
        if node.get("t") == "Str":
            return node["c"]
        if node.get("t") == "Math":
            return node["c"][1]
        return "".join(_plain_text(v) for v in node.values() if isinstance(v, (list, dict)))
    return ""


def _images(node) -> list[str]:
    found = []

    def walk(n):
        if isinstance(n, list):
            for x in n:
                walk(x)
        elif isinstance(n, dict):
            if n.get("t") == "Image":
                found.append(n["c"][2][0])
            for v in n.values():
                if isinstance(v, (list, dict)):
                    walk(v)
    walk(node)
    return found


def display_maths(blocks: list) -> list[str]:
    """The TeX of every display equation."""
    out = []

    def walk(n):
        if isinstance(n, list):
            for x in n:
                walk(x)
        elif isinstance(n, dict):
            if n.get("t") == "Math" and n["c"][0]["t"] == "DisplayMath":
                out.append(n["c"][1])
            for v in n.values():
                if isinstance(v, (list, dict)):
                    walk(v)
    walk(blocks)
    return out


def script_size_in_vectors(tex_snippets: list[str]) -> list[str]:
    """Fractions at the top of a matrix cell that LaTeX would set at script size (\\frac or
    \\tfrac, not \\dfrac) in display equations."""
    from derivations.report.layout import MATRICES, parse
    problems = []

    def walk(nodes, in_cell, tex):
        for node in nodes:
            if node.kind == "cmd" and node.name in ("frac", "tfrac") and in_cell:
                problems.append(f"\\{node.name} in a matrix cell (script size): "
                                f"{node.src[:60]} in {tex[:80]}")
            elif node.kind == "env":
                for row in node.rows:
                    for cell in row:
                        walk(cell, node.name in MATRICES, tex)
            elif node.kind in ("group", "delim"):
                walk(node.items, in_cell, tex)
    for tex in tex_snippets:
        walk(parse(tex), False, tex)
    return problems


def check_markdown(markdown: Path) -> list[str]:
    blocks = ast_blocks(markdown)
    return figures_without_caption(blocks) + script_size_in_vectors(display_maths(blocks))


if __name__ == "__main__":
    found = []
    for arg in sys.argv[1:]:
        path = Path(arg)
        found += [f"{path}: {p}" for p in
                  (check_pdf(path) if path.suffix == ".pdf" else check_markdown(path))]
    print("\n".join(found) or "no problems")
    sys.exit(1 if found else 0)
