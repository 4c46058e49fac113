"""Templates to Markdown: jinja2 in its sandbox, with delimiters that leave LaTeX braces alone.

Variables are << x >>, statements <% ... %>, comments <# ... #>. An assignment's own folder
templates/<name>/ overrides the edition's templates/<edition>/ file by file, and a template may
extend the edition's version of itself as "base/<file>" to replace only some blocks.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import jinja2
from jinja2.sandbox import SandboxedEnvironment

from .errors import InputError
from .notation import latex as to_latex
from .notation import number

TEMPLATES = Path(__file__).resolve().parent.parent / "templates"
EDITIONS = ("en", "zh")
ENTRY = "report.md.j2"


class TemplateError(InputError):
    """A template that does not render: the file, the line and what went wrong."""


def latex_filter(value: Any) -> str:
    """LaTeX of a sympy object; strings (already LaTeX from results.json) pass through."""
    return value if isinstance(value, str) else to_latex(value)


def environment(name: str, edition: str, root: Path = TEMPLATES) -> SandboxedEnvironment:
    edition_dir = root / edition
    if not edition_dir.is_dir():
        raise InputError(f"no templates for edition {edition!r} in {root}",
                         accepted=", ".join(EDITIONS))
    override = root / name / edition if (root / name / edition).is_dir() else root / name
    search = [str(d) for d in (override, edition_dir) if d.is_dir()]
    if override == edition_dir:
        search = [str(edition_dir)]
    env = SandboxedEnvironment(
        loader=jinja2.ChoiceLoader([
            jinja2.PrefixLoader({"base": jinja2.FileSystemLoader(str(edition_dir))}),
            jinja2.FileSystemLoader(search)]),
        block_start_string="<%", block_end_string="%>",
        variable_start_string="<<", variable_end_string=">>",
        comment_start_string="<#", comment_end_string="#>",
        undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
        trim_blocks=True, lstrip_blocks=True, autoescape=False)
    env.filters["latex"] = latex_filter
    env.filters["num"] = number
    return env


def render(context: dict[str, Any], *, name: str, edition: str = "en",
           root: Path = TEMPLATES) -> str:
    env = environment(name, edition, root)
    try:
        return env.get_template(ENTRY).render(**context)
    except jinja2.TemplateSyntaxError as exc:
        raise TemplateError(exc.message or "syntax error", file=_where(exc.filename, root),
                            line=exc.lineno) from None
    except jinja2.UndefinedError as exc:
        file, line = _template_frame(exc, root)
        raise TemplateError(f"{exc.message}", file=file, line=line,
                            accepted="the context's names: " + ", ".join(sorted(context))) from None
    except jinja2.TemplateNotFound as exc:
        raise TemplateError(f"template {exc.name!r} not found", file=str(root / edition),
                            accepted="files in templates/<edition>/ or templates/<name>/") from None
    except jinja2.TemplateError as exc:
        file, line = _template_frame(exc, root)
        raise TemplateError(str(exc), file=file, line=line) from None


def _where(filename: str | None, root: Path) -> str | None:
    if not filename:
        return None
    try:
        return str(Path(filename).resolve().relative_to(root.parent))
    except ValueError:
        return filename


def _template_frame(exc: BaseException, root: Path) -> tuple[str | None, int | None]:
    """The innermost traceback frame that belongs to a template file."""
    tb, found = exc.__traceback__, (None, None)
    while tb is not None:
        filename = tb.tb_frame.f_code.co_filename
        if filename.endswith(".j2"):
            found = (_where(filename, root), tb.tb_lineno)
        tb = tb.tb_next
    return found
