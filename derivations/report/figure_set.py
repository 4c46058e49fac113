"""A report's figures: what to draw from the results, their key, and drawing or reusing them.

The figures depend on what they show (the solutions' values, the pose, the motion) and on the
drawing code, nothing else: their key hashes exactly that, and a report folder's figures are
reused while it is unchanged (`figures/drawn-from.json` records it).
"""
from __future__ import annotations

import json
import shutil
import time
from importlib import metadata
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .. import store
from .drawing import FONTS, Drawing, Job
from ..notation import cost_letters
from .glossary import glossary
from .publish import find_cjk_fonts

STILL = {"arm": "arm.svg", "qdd": "qdd.svg", "tau": "tau.svg"}
MOTION = {"motion_qd": "motion-qd.svg", "motion_tau": "motion-tau.svg",
          "motion_error": "motion-error.svg", "motion_poses": "motion-poses.svg"}
FIGURE_KEY = "drawn-from.json"  # in figures/: which inputs the English figures were drawn from
CJK_FIGURE_FONT = "NotoSerifCJK-Regular.ttc"  # the zh PDF's body font: the figures' Chinese


def edition_name(name: str, edition: str) -> str:
    """A figure's job name in an edition: `arm` in English, `arm.zh` in Chinese."""
    return name if edition == "en" else f"{name}.{edition}"


def edition_file(file: str, edition: str) -> str:
    """A figure's file in an edition: `arm.svg` in English, `arm.zh.svg` in Chinese."""
    return file if edition == "en" else file.replace(".svg", f".{edition}.svg")


def record(edition: str) -> str:
    """The file in figures/ that says which inputs an edition's figures were drawn from."""
    return FIGURE_KEY if edition == "en" else f"drawn-from.{edition}.json"


def edition_of(name: str) -> str:
    return name.partition(".")[2] or "en"


def figure_jobs(results: dict[str, Any], folder: Path, series: dict[str, Any] | None = None,
                editions: tuple[str, ...] = ("en",)) -> dict[str, Job]:
    """What to draw, by figure name, into `folder`, for each of `editions`: the arm and the
    bars, and the motion if its `series` are given; a placeholder where parameters have no
    values. Each edition has its own copy of every figure, its words from the glossary
    (edition_name, edition_file). `results` is results.json's content, or the part of it the
    figures show (results.figure_data)."""
    jobs: dict[str, Job] = {}
    for edition in editions:
        jobs |= {edition_name(name, edition): job
                 for name, job in _edition_jobs(results, folder, series, edition).items()}
    return jobs


def cost_names(results: dict[str, Any]) -> dict[str, str]:
    """The costs as the figures name them, in every edition: by their symbols, $H_A$, $H_B$,
    … (report.context.cost_letters), which the captions explain; a symbol is mathtext, which
    draws the same in every edition, and a short legend or panel title fits its figure."""
    letters = cost_letters(results.get("cost_order") or list(results["solutions"]))
    return {cid: f"$H_{{{letters[cid]}}}$" for cid in results["solutions"]}


def cjk_fonts() -> list[str]:
    """The font file the zh figures draw their Chinese with; where it is missing, the error
    says what to install (publish.find_cjk_fonts)."""
    return [str(p) for p in find_cjk_fonts() if p.name == CJK_FIGURE_FONT]


def _edition_jobs(results: dict[str, Any], folder: Path, series: dict[str, Any] | None,
                  edition: str) -> dict[str, Job]:
    words = glossary(edition)["figures"]
    names = cost_names(results)
    fonts = {} if edition == "en" else {FONTS: cjk_fonts()}

    def file(stem: str) -> Path:
        return folder / edition_file(stem, edition)
    jobs: dict[str, Job] = {"arm": arm_job(results, folder, edition)}
    needs = _needs(results, edition)
    sols = results["solutions"]
    n = results["robot"]["dof"]
    for key, symbol, unit in (("qdd", "q̈", "rad/s²"), ("tau", "τ", "N·m")) if sols else ():
        values = {names[cid]: [e["value"] for e in s[key]] for cid, s in sols.items()}
        path = file(STILL[key])
        if any(v is None for vals in values.values() for v in vals):
            jobs[key] = Job("placeholder", (needs,), path, dict(fonts))
        else:
            jobs[key] = Job("bars", ([f"{symbol}{i}" for i in range(1, n + 1)], values), path,
                            {"ylabel": f"{symbol} ({unit})", **fonts})
    if series is not None:
        jobs |= motion_jobs(series, folder, edition, names)
    return jobs


def arm_job(problem: dict[str, Any], folder: Path, edition: str = "en") -> Job:
    """The arm at its pose with p̈ and gravity in an edition, from what the problem states
    (results.json, or results.serialise.statement); a placeholder where parameters have no
    values."""
    words = glossary(edition)["figures"]
    fonts = {} if edition == "en" else {FONTS: cjk_fonts()}
    file = folder / edition_file(STILL["arm"], edition)
    geometry = problem.get("geometry")
    pdd = [e["value"] for e in problem["state"]["pdd"]]
    gravity = [e["value"] for e in problem["robot"]["gravity"]]
    if geometry and "path" in geometry and None not in pdd:  # a spatial arm: its four views
        axes = problem["robot"]["task"]  # the coordinates p̈ prescribes; the others drawn as 0
        pdd = [pdd[axes.index(a)] if a in axes else 0.0 for a in ("x", "y", "z")]  # no ω̇
        legend = {"joint": words["joint"], "com": words["centre_of_mass"],
                  "end_effector": words["end_effector"]}
        legend["views"] = {view: words[f"view_{view}"] for view in ("front", "side", "top", "iso")}
        return Job("spatial_arm", (geometry["path"], geometry["joints"], geometry["coms"], pdd),
                   file, {"gravity": tuple(gravity) if None not in gravity else (0.0, 0.0, -1.0),
                          "labels": legend, **fonts})
    if geometry and None not in pdd:
        legend = {"joint": words["joint"], "com": words["centre_of_mass"],
                  "end_effector": words["end_effector"]}
        return Job("arm", (geometry["joints"], geometry["coms"], pdd), file,
                   {"gravity": tuple(gravity) if None not in gravity else (0.0, -1.0),
                    "labels": legend, **fonts})
    return Job("placeholder", (_needs(problem, edition),), file, dict(fonts))


def _needs(problem: dict[str, Any], edition: str) -> str:
    missing = [k for k, v in problem["parameters"].items() if v is None]
    return glossary(edition)["figures"]["needs_values"].replace("{names}", ", ".join(missing))


def motion_jobs(data: dict[str, Any], folder: Path, edition: str = "en",
                names: dict[str, str] | None = None) -> dict[str, Job]:
    """The simulated motion of every cost in an edition: joint speeds, ‖τ‖, tracking error,
    poses; the costs by their `names` (cost_names; their ids where not given)."""
    words = glossary(edition)["figures"]
    fonts = {} if edition == "en" else {FONTS: cjk_fonts()}
    series = {(names or {}).get(c, c): s for c, s in data["series"].items()}
    timing = {"stops": {c: s["stop"] for c, s in series.items()}, "duration": data["duration"],
              "xlabel": words["time"], **fonts}

    def file(stem: str) -> Path:
        return folder / edition_file(stem, edition)
    return {
        "motion_qd": Job("joint_velocity", ({c: (s["t"], s["qd"]) for c, s in series.items()},),
                         file(MOTION["motion_qd"]), {**timing, "stopped": words["stopped"]}),
        "motion_tau": Job("torque_norm", ({c: (s["t"], s["tau_norm"]) for c, s in series.items()},),
                          file(MOTION["motion_tau"]), timing),
        "motion_error": Job("tracking_error",
                            ({c: (s["t"], s["position_error"]) for c, s in series.items()},),
                            file(MOTION["motion_error"]),
                            {**timing, "unresolved": words["unresolved"],
                             "floor": min(s["position_error_floor"] for s in series.values())}),
        "motion_poses": Job("arm_strip", ({c: s["poses"] for c, s in series.items()},
                                          data["path"]), file(MOTION["motion_poses"]),
                            {"axes": tuple(data.get("axes", ("x", "y"))), **fonts}),
    }


def figure_paths(jobs: dict[str, Job]) -> dict[str, str]:
    """The figures by name, as the report links them: paths from the report folder."""
    return {name: f"figures/{job.path.name}" for name, job in jobs.items()}


def edition_paths(paths: dict[str, str], edition: str) -> dict[str, str]:
    """The figures one edition shows, by their plain names (`arm`): its own copies."""
    return {name.partition(".")[0]: path for name, path in paths.items()
            if edition_of(name) == edition}


def by_edition(jobs: dict[str, Job]) -> dict[str, dict[str, Job]]:
    groups: dict[str, dict[str, Job]] = {}
    for name, job in jobs.items():
        groups.setdefault(edition_of(name), {})[name] = job
    return groups


def owned_files(editions: tuple[str, ...]) -> tuple[str, ...]:
    """The files of figures/ that a build of `editions` writes whole (files.replace_dir): each
    edition's figures (SVG, and PDF for the .tex) and its record; other editions' stay."""
    files = []
    for edition in editions:
        for svg in (*STILL.values(), *MOTION.values()):
            files += [edition_file(svg, edition), edition_file(svg, edition)[:-4] + ".pdf"]
        files.append(record(edition))
    return tuple(files)


def figure_key(jobs: dict[str, Job]) -> str:
    """A hash of everything the figures depend on: what they show, the drawing code, matplotlib,
    and the fallback fonts (by name and size)."""
    fonts = sorted({f for job in jobs.values() for f in job.kwargs.get(FONTS, ())})
    material = {"matplotlib": metadata.version("matplotlib"),
                "jobs": [[name, job.kind, job.args, job.path.name, job.kwargs]
                         for name, job in jobs.items()]}
    if fonts:
        material["fonts"] = [[Path(f).name, Path(f).stat().st_size] for f in fonts]
    return store.digest(json.loads(json.dumps(material)), code=("derivations.report.drawing",))


def count(motion: bool, editions: int = 1) -> int:
    """How many figures a report has: the still ones, and the motion's if it has one, in each
    of its editions."""
    return (len(STILL) + (len(MOTION) if motion else 0)) * editions


class Figures:
    """The figures of one build, written into `folder` (a staging folder's figures/): each
    edition's reused from a previous report's folder when they were drawn from the same key,
    else drawn in `executor`'s processes (or here, without one) while the text is rendered and
    converted."""

    def __init__(self, folder: Path, executor=None):
        self.folder, self.executor = Path(folder), executor
        self.drawing: Drawing | None = None
        self.paths: dict[str, str] | None = None
        self.note, self.seconds, self._done = "", 0.0, False
        self._own = None  # a pool started by start(), for stop() to shut down
        self._records: dict[str, dict] = {}  # edition -> what its record will say

    def start(self, jobs: dict[str, Job], previous: Path | None = None, *,
              pool: Callable[[int], Any] | None = None) -> None:
        """Begin: copy an edition's figures from `previous` (a report folder) if they are
        these, else draw them (in processes of `pool(len(jobs))` when this has no executor;
        it is shut down by stop())."""
        self.paths = figure_paths(jobs)
        self.folder.mkdir(parents=True, exist_ok=True)
        todo: dict[str, Job] = {}
        for edition, group in by_edition(jobs).items():
            saved = {"key": figure_key(group), "figures": figure_paths(group)}
            if previous is None or not self._reuse(edition, saved, previous):
                self._records[edition] = saved
                todo |= group
        if not todo:
            self.note, self._done = "unchanged, reused", True
            return
        if self.executor is None and pool is not None and len(todo) > 1:
            self.executor = self._own = pool(len(todo))
        self.drawing = Drawing(todo, self.executor)
        self.note = ("drawn while the checks ran" if self.executor is not None
                     else "beside the text's conversion")
        if len(todo) < len(jobs):
            self.note += f", {len(jobs) - len(todo)} unchanged, reused"

    def _reuse(self, edition: str, saved: dict, previous: Path) -> bool:
        old = previous / "figures" / record(edition)
        try:
            found = json.loads(old.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return False
        if found != saved or not all((previous / p).is_file() for p in saved["figures"].values()):
            return False
        for rel in saved["figures"].values():
            shutil.copy2(previous / rel, self.folder / Path(rel).name)
        shutil.copy2(old, self.folder / old.name)
        return True

    def wait(self) -> None:
        """Return when every figure is written (the first call waits; later ones return)."""
        if self._done:
            return
        started = time.perf_counter()
        self.drawing.wait()
        self.seconds = self.drawing.seconds or time.perf_counter() - started
        for edition, saved in self._records.items():
            (self.folder / record(edition)).write_text(json.dumps(saved, indent=1) + "\n",
                                                       encoding="utf-8")
        self._done = True

    def summary(self) -> str:
        """The figures line of the build's log (for the first edition; later ones share them)."""
        line = f"figures {self.seconds:6.2f} s  ({len(self.paths)} figures, {self.note})"
        self.note, self.seconds = "as for the first edition", 0.0
        return line

    def stop(self) -> None:
        """Cancel what is not drawn yet, and wait for what is being drawn (it writes files)."""
        if self.drawing is not None and not self._done:
            self.drawing.stop()
        if self._own is not None:
            self._own.shutdown(cancel_futures=True)
            self._own = None
