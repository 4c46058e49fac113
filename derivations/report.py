"""The report stage: results.json to figures, Markdown, PDF, HTML and LaTeX, all or nothing.

Everything is built in a staging folder beside the target and moved into place only when every
output exists, so a failed build leaves the previous report as it was.
"""
from __future__ import annotations

import datetime as _dt
import json
import os
import tempfile
import time
from importlib import metadata as _metadata
from pathlib import Path
from typing import Any

from . import context as _context
from . import figures, publish
from .errors import InputError
from .files import remove_stale, replace_dir
from .render import render

FORMATS = ("pdf", "html", "tex")


def versions() -> dict[str, str]:
    pandoc = publish.run_pandoc(["--version"], Path.cwd()).splitlines()[0].split()[-1]
    return {"sympy": _metadata.version("sympy"), "pandoc": pandoc,
            "typst": _metadata.version("typst")}


def build_date() -> str:
    stamp = publish.source_date_epoch()
    return _dt.datetime.fromtimestamp(stamp, _dt.timezone.utc).strftime("%Y-%m-%d")


def provenance(results: dict[str, Any]) -> dict[str, str]:
    v = versions()
    return {"assignment": results["source"]["path"], "assignment_sha256": results["source"]["sha256"],
            "code_version": results.get("code_version", ""), "build_date": build_date(),
            "sympy": v["sympy"], "pandoc": v["pandoc"], "typst": v["typst"]}


def draw_figures(results: dict[str, Any], folder: Path, results_dir: Path | None = None
                 ) -> dict[str, str]:
    """The arm and the bars, as SVG; a placeholder where parameters have no values."""
    folder.mkdir(parents=True, exist_ok=True)
    out: dict[str, str] = {}
    geometry = results.get("geometry")
    pdd = [e["value"] for e in results["state"]["pdd"]]
    gravity = [e["value"] for e in results["robot"]["gravity"]]
    missing = [k for k, v in results["parameters"].items() if v is None]
    needs = f"this figure needs numeric values for {', '.join(missing)}"
    if geometry and None not in pdd:
        figures.arm_figure(geometry["joints"], geometry["coms"], pdd, folder / "arm.svg",
                           gravity=tuple(gravity) if None not in gravity else (0.0, -1.0))
    else:
        figures.placeholder_figure(needs, folder / "arm.svg")
    out["arm"] = "figures/arm.svg"
    sols = results["solutions"]
    n = results["robot"]["dof"]
    for key, symbol, unit in (("qdd", "q̈", "rad/s²"), ("tau", "τ", "N·m")):
        series = {cid: [e["value"] for e in s[key]] for cid, s in sols.items()}
        path = folder / f"{key}.svg"
        if any(v is None for vals in series.values() for v in vals):
            figures.placeholder_figure(needs, path)
        else:
            figures.bars_figure([f"{symbol}{i}" for i in range(1, n + 1)], series, path,
                                ylabel=f"{symbol} ({unit})")
        out[key] = f"figures/{key}.svg"
    series_path = results_dir / "trajectory.json" if results_dir else None
    if results.get("trajectory") and series_path:
        try:
            series = json.loads(series_path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise InputError(f"cannot read the simulated motion: {exc}", file=str(series_path),
                             accepted="the trajectory.json that `results` writes beside "
                                      "results.json (run `make results` again)") from None
        out |= draw_motion(series, folder)
    return out


def draw_motion(data: dict[str, Any], folder: Path) -> dict[str, str]:
    """The simulated motion of every cost: joint speeds, ‖τ‖, tracking error, poses."""
    from . import trajectory_figures as tf
    series = data["series"]
    stops = {c: s["stop"] for c, s in series.items()}
    files = {
        "motion_qd": tf.joint_velocity_figure({c: (s["t"], s["qd"]) for c, s in series.items()},
                                              folder / "motion-qd.svg", stops=stops,
                                              duration=data["duration"]),
        "motion_tau": tf.torque_norm_figure({c: (s["t"], s["tau_norm"]) for c, s in series.items()},
                                            folder / "motion-tau.svg", stops=stops,
                                            duration=data["duration"]),
        "motion_error": tf.tracking_error_figure(
            {c: (s["t"], s["position_error"]) for c, s in series.items()},
            folder / "motion-error.svg", stops=stops, duration=data["duration"]),
        "motion_poses": tf.arm_strip_figure({c: s["poses"] for c, s in series.items()},
                                            data["path"], folder / "motion-poses.svg"),
    }
    return {k: f"figures/{Path(p).name}" for k, p in files.items()}


FIGURE_KEY = "drawn-from.json"  # in figures/: which inputs the figures were drawn from


def figure_key(results_path: Path) -> str:
    """A hash of everything the figures depend on: the results, the motion, the drawing code."""
    import hashlib
    import matplotlib
    digest = hashlib.sha256(matplotlib.__version__.encode())
    here = Path(__file__).resolve().parent
    for path in (results_path, results_path.parent / "trajectory.json",
                 here / "figures.py", here / "trajectory_figures.py", Path(__file__)):
        digest.update(path.read_bytes() if path.is_file() else b"-")
    return digest.hexdigest()


def reuse_figures(key: str, out_dir: Path, staging: Path) -> dict[str, str] | None:
    """The figures already in out_dir, copied into staging, if they were drawn from `key`."""
    import shutil
    try:
        saved = json.loads((out_dir / "figures" / FIGURE_KEY).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    files = saved.get("figures", {})
    if saved.get("key") != key or not all((out_dir / p).is_file() for p in files.values()):
        return None
    (staging / "figures").mkdir(parents=True, exist_ok=True)
    for rel in files.values():
        shutil.copy2(out_dir / rel, staging / rel)
    shutil.copy2(out_dir / "figures" / FIGURE_KEY, staging / "figures" / FIGURE_KEY)
    return files


def build(results_path: Path, out_dir: Path, *, edition: str = "en", engine: str = "typst",
          formats: tuple[str, ...] = FORMATS, templates: Path | None = None,
          log=print) -> dict[str, Path]:
    results_path, out_dir = Path(results_path), Path(out_dir)
    try:
        results = json.loads(results_path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read results: {exc}", file=str(results_path),
                         accepted="a results.json written by `python -m derivations results`") from None
    name = results["name"]
    stem = name if edition == "en" else f"{name}.{edition}"
    out_dir.mkdir(parents=True, exist_ok=True)
    if edition == "zh" and "pdf" in formats and engine == "typst":
        publish.find_cjk_fonts()  # a missing font stops the build before anything is drawn
    remove_stale(out_dir.parent, f".{stem}.build-")
    staging = Path(tempfile.mkdtemp(prefix=f".{stem}.build-", dir=out_dir.parent))
    try:
        t = time.perf_counter()
        key = figure_key(results_path)
        figs = reuse_figures(key, out_dir, staging)
        if figs is None:
            figs = draw_figures(results, staging / "figures", results_path.parent)
            (staging / "figures" / FIGURE_KEY).write_text(
                json.dumps({"key": key, "figures": figs}, indent=1) + "\n", encoding="utf-8")
            log(f"figures {time.perf_counter() - t:6.2f} s")
        else:
            log(f"figures {time.perf_counter() - t:6.2f} s  (unchanged, reused)")
        t = time.perf_counter()
        prov = provenance(results)
        ctx = _context.build(results, provenance=prov, figures=figs, edition=edition)
        kwargs = {"root": templates} if templates else {}
        markdown = render(ctx, name=name, edition=edition, **kwargs)
        md_path = staging / f"{stem}.md"
        md_path.write_text(markdown, encoding="utf-8")
        log(f"render  {time.perf_counter() - t:6.2f} s")
        sha = publish.sha256_file(md_path)
        meta = {"title": ctx["title"], "source_sha256": sha,
                "assignment": f"{prov['assignment']} (sha256 {prov['assignment_sha256'][:12]})",
                "code_version": prov["code_version"], "build_date": prov["build_date"]}
        done = publish.build(md_path, staging, stem, edition=edition, metadata=meta,
                             engine=engine, formats=formats)
        for step in ("pdf", "html", "tex"):
            if step in done.seconds:
                log(f"{step:<7} {done.seconds[step]:6.2f} s")
        replace_dir(staging, out_dir)
    except BaseException:
        import shutil
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return {"md": out_dir / f"{stem}.md", **{k: out_dir / p.name for k, p in done.items()}}
