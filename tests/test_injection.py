"""Text from data is text: hostile words in every field of an assignment and a claims file come
out of every format as the same characters, never as markup, code or a file read."""
import json
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest
import yaml
from pypdf import PdfReader

from derivations.compute import Options
from derivations.pipeline import ReportOptions, build
from derivations.report import markup
from tests.conftest import HANG, CHROMIUM, LATEX, ROOT, skip_unless

SECRET_NAME = "secret-of-the-machine.txt"
MARK = "PWNED"
# One of each way words could become markup in Markdown, HTML, LaTeX, typst or YAML.
HOSTILE = [
    "<script>document.body.setAttribute('data-pwned', 'script')</script>",
    "<img src=x onerror=\"document.body.setAttribute('data-pwned', 'onerror')\">",
    "<svg onload=alert(1)>", "<details open ontoggle=alert(1)>",
    "[click](javascript:alert(1))", "<javascript:alert(1)>",
    "```{=html}\n<b onclick=alert(1)>raw</b>\n```",
    "`<i onmouseover=alert(1)>`{=html}",
    "\\input{{SECRET}}", "$\\input{{SECRET}}$", "$$\\openin5={SECRET}$$",
    "```{=latex}\n\\input{{SECRET}}\n```",
    "```{=typst}\n#panic(\"" + MARK + "\")\n```",
    "\n# An injected heading\n", "| a | b |\n|---|---|", "@cite", "![x]({SECRET})",
    "\" \\ \"quoted\"\nabstract: injected", "1. list", "> quote", "***",
]


def hostile(secret: Path) -> str:
    return " ".join(h.replace("{SECRET}", str(secret)) for h in HOSTILE)


def write_assignment(folder: Path, secret: Path) -> Path:
    words = hostile(secret)
    data = yaml.safe_load((ROOT / "data" / "two_link.yaml").read_text())
    data.pop("name")  # the file's stem, evil
    data["title"] = words
    data["description"] = words
    data["parameters"]["l1"]["unit"] = "m | <b>" + words[:80]
    data["parameters"]["l1"]["description"] = words
    data["costs"] = ["joint", {"id": "evil", "weight": [[2, 0], [0, 1]], "label": words}]
    data["editions"] = {"zh": {"title": words, "description": words}}
    path = folder / "evil.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    claims = {"assignment": "evil.yaml", "claims": [
        {"id": "evil.statement", "kind": "statement", "section": words,
         "text": words, "original": words, "verdict": "wrong", "reason": words,
         "reason_zh": words, "latex": "\\input{" + str(secret) + "}"},
        {"id": "evil.value", "kind": "value", "section": words, "quantity": "qdd",
         "cost": "joint", "latex": "\\input{" + str(secret) + "} + \\begin{pmatrix}1\\\\2"
                                   "\\end{pmatrix}", "note": words},
    ]}
    (folder / "evil_claims.yaml").write_text(yaml.safe_dump(claims, allow_unicode=True))
    return path


@pytest.fixture(scope="module")
def injected(tmp_path_factory):
    skip_unless("fonts-noto-cjk")  # the zh PDF
    folder = tmp_path_factory.mktemp("injected")
    secret = folder / SECRET_NAME
    secret.write_text(f"{MARK}: the contents of a file no report may show\n")
    path = write_assignment(folder, secret)
    out = folder / "out"
    build(path, out, Options(random_cases=-1, claims=folder / "evil_claims.yaml"),
          ReportOptions(editions=("en", "zh"), formats=("pdf", "html", "tex")),
          log=lambda *_: None)
    return out, secret


def test_the_front_matter_holds_only_the_templates_keys(injected):
    out, _ = injected
    for md in ("evil.md", "evil.zh.md"):
        front = (out / md).read_text().split("---\n")[1]
        assert set(yaml.safe_load(front)) == {"title", "subtitle", "date", "lang"}, md


def test_the_html_has_no_markup_from_data(injected):
    out, _ = injected
    for page in ("evil.html", "evil.zh.html"):
        html = (out / page).read_text()
        body = html.split("<body", 1)[1]
        assert "<script" not in body, page
        assert not re.search(r"<[^>]+\son\w+\s*=", body), page  # onload=, onerror=, ...
        assert not re.search(r"<a [^>]*href=\"javascript:", body), page
        assert "<svg onload" not in body and "<details open" not in body
        assert "An injected heading</h" not in body  # no heading from a description
        assert "&lt;script&gt;document.body" in body  # shown as the characters it is


def test_the_latex_reads_no_file_and_has_no_command_from_data(injected, tmp_path):
    out, secret = injected
    tex = (out / "evil.tex").read_text()
    assert f"\\input{{{secret}}}" not in tex and "\\openin5" not in tex.replace(
        "\\textbackslash{}openin5", "")
    skip_unless(*LATEX)
    work = tmp_path / "tex"
    shutil.copytree(out, work)
    # stock TeX Live settings, not the build's paranoid ones: what anyone compiling it gets
    env = {k: v for k, v in os.environ.items() if k not in ("openin_any", "openout_any")}
    subprocess.run(["xelatex", "-interaction=nonstopmode", "evil.tex"], cwd=work, env=env,
                   capture_output=True, timeout=HANG)
    log = (work / "evil.log").read_text(errors="replace")
    assert SECRET_NAME not in log.split("(./evil.aux")[0].split("evil.tex")[-1] or \
        f"({secret}" not in log
    text = "\n".join(page.extract_text() for page in PdfReader(work / "evil.pdf").pages)
    assert f"{MARK}: the contents" not in text


def test_the_pdf_ran_no_typst_from_data_and_shows_the_words(injected):
    out, _ = injected
    skip_unless("poppler-utils")
    text = subprocess.run(["pdftotext", str(out / "evil.pdf"), "-"], capture_output=True,
                          text=True).stdout
    assert f"{MARK}: the contents" not in text
    assert "#panic" in text.replace("\u00ad", "")  # the raw block, shown as its characters


def test_the_html_runs_no_script_in_a_browser(injected):
    skip_unless("chromium")
    chromium = CHROMIUM
    from playwright.sync_api import sync_playwright
    out, _ = injected
    dialogs = []
    with tempfile.TemporaryDirectory(prefix="chromium-profile-") as profile, \
            sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            profile, executable_path=chromium, headless=True,
            args=["--headless", "--no-sandbox", "--disable-gpu",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--no-first-run"])
        page = context.new_page()
        page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
        page.goto((out / "evil.html").resolve().as_uri(), wait_until="load")
        for selector in ("details", "svg", "img", "b", "i"):
            for element in page.query_selector_all(selector):
                # a guard against a hang, not a speed budget: a busy machine is slow to hover
                element.hover(force=True, timeout=HANG * 1000) if element.is_visible() else None
        page.wait_for_timeout(300)
        pwned = page.evaluate("document.body.getAttribute('data-pwned')")
        context.close()
    assert pwned is None and dialogs == []


@pytest.mark.parametrize("words", HOSTILE)
def test_every_hostile_snippet_is_escaped(words):
    shown = markup.text(words)
    outside_code = re.sub(r"(`+).+?\1", "", shown)  # a code span shows its text verbatim
    assert "<" not in outside_code.replace("\\<", "")
    assert "[" not in outside_code.replace("\\[", "")
    for span in re.finditer(r"(`+).+?\1", shown):  # no raw attribute after a code span
        assert not shown[span.end():].startswith("{"), shown
    assert "\n" not in shown and not re.match(r"^(#|>|\d+\.|- |\|)", shown)


@pytest.mark.parametrize("tex", [r"\frac{1}{2} \ddot{q}^{\top} M \ddot{q}", r"\lambda_{1}",
                                 r"\begin{pmatrix} 1 & 0 \\ 0 & 1 \end{pmatrix}",
                                 r"\mathcal{L} = \tfrac{1}{2}\,\tau^{\top}\tau"])
def test_math_from_data_within_the_subset_stays_math(tex):
    assert markup.math(tex) == tex
    assert markup.text(f"see ${tex}$") == f"see ${tex}$"


@pytest.mark.parametrize("tex", [r"\input{/etc/passwd}", r"\def\x{1}\x", r"x % comment",
                                 r"\href{javascript:alert(1)}{x}", r"\catcode`\^^@=11",
                                 r"\begin{verbatim}x\end{verbatim}", r"a & b", r"{\x",
                                 r"\csname input\endcsname"])
def test_math_outside_the_subset_is_refused(tex):
    assert markup.math(tex) is None
    assert "$" not in markup.text(f"${tex}$").replace("\\$", "")


def test_results_json_keeps_the_words_as_written(injected):
    out, secret = injected
    data = json.loads((out / "results.json").read_text())
    assert data["title"] == hostile(secret).strip() or "<script>" in data["title"]
