"""``purcell reproduce``: every simulation result of the paper, as one folder a reader can check.

:func:`reproduce` computes each result with the public API (:mod:`purcell.report._results`), draws it
(:mod:`purcell.report._figures`, built on :mod:`purcell.plot`), and writes a reproduction note
(``report.md``, a self-contained ``report.html``), the figures (PNG and PDF), the animations (GIF) and
``results.json``. Everything is made in a temporary folder first and moved into place only when all of
it is ready, so a failed or interrupted run leaves the folder as it was. The output is a function of
the package version and the settings alone: a rerun writes the same bytes.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .. import _budget
from .._errors import DataError
from .._output import check_folder_writable, write_files
from . import _document as doc
from . import _results
from ._paper import FIG6_RUNS, FIG9_RUNS, TABLE2_SETTINGS

__all__ = ["RESULTS", "FORMATS", "Settings", "Reproduction", "reproduce"]

#: The report computes on the numpy backend: the reference path, which the time histories use too (so a
#: value in two tables is the same to the bit), the same with numba installed or not, and no first-run
#: compile; a report's few hundred gaits take no longer on it.
BACKEND = "numpy"

#: The results a run can hold, in the order of the note: name -> what the paper calls it.
RESULTS = {
    "loops": "the five gait types (Figs. 1b, 5, 8)",
    "fig6": "time histories of gaits 1-3 (Fig. 6)",
    "fig9": "time histories of gaits 4 and 5 (Fig. 9)",
    "table1": "small-amplitude scaling (Table I, Theorems 5-6)",
    "table2": "net motion per period (Table II)",
    "fig15": "the square gait's amplitude (Fig. 15)",
    "snapshots": "the swimmers over a period",
    "curvature": "constraint curvature with the gaits",
    "animations": "animations of gaits 1-5 (supplementary movies)",
}

#: The formats of the note.
FORMATS = ("md", "html")

#: The file that marks a folder as written by :func:`reproduce`, listing what it wrote.
MANIFEST = ".purcell-reproduce.json"


@dataclass(frozen=True)
class Settings:
    """How finely each result is computed (``quick``: fewer points, for tests and a first look)."""

    quick: bool
    history_samples: int
    fig15_points: int
    curvature_points: int
    animation_frames: int
    dpi: int = 150
    backend: str = BACKEND

    @classmethod
    def of(cls, quick: bool) -> Settings:
        if quick:
            return cls(True, history_samples=60, fig15_points=60, curvature_points=21, animation_frames=8)
        return cls(False, history_samples=200, fig15_points=359, curvature_points=81, animation_frames=60)


@dataclass(frozen=True)
class Reproduction:
    """What a run wrote: the folder, its files (relative paths), and the content of results.json."""

    folder: Path
    files: tuple[str, ...]
    results: dict


def _names(value, what: str) -> list[str]:
    """A list of names from a sequence of them or one comma-separated string."""
    example = "md,html" if what == "--format" else "table2,fig15"
    if isinstance(value, bytes | bytearray | dict | set):
        raise DataError(f"{what} {value!r}: give names, e.g. {example}")
    if isinstance(value, str):
        value = [v.strip() for v in value.split(",") if v.strip()]
    try:
        names = list(value)
    except TypeError:
        raise DataError(f"{what} {value!r}: give names, e.g. {example}") from None
    if not all(isinstance(n, str) for n in names):
        raise DataError(f"{what} {names!r}: give names, e.g. {example}")
    return names


def check_selection(only: Sequence[str] | None, formats: Sequence[str]) -> tuple[list[str], list[str]]:
    """The results (in the note's order) and formats chosen; unknown names, and an empty choice, are
    refused (``only=None`` is every result)."""
    chosen = list(RESULTS) if only is None else list(dict.fromkeys(_names(only, "--only")))
    if not chosen:
        raise DataError(f"--only: name at least one result, from {', '.join(RESULTS)}")
    unknown = [n for n in chosen if n not in RESULTS]
    if unknown:
        raise DataError(f"--only {','.join(unknown)}: not a result; choose from {', '.join(RESULTS)}")
    formats = list(dict.fromkeys(_names(formats, "--format")))
    bad = [f for f in formats if f not in FORMATS]
    if bad or not formats:
        raise DataError(f"--format {','.join(bad) or '(none)'}: choose md, html or md,html")
    return [n for n in RESULTS if n in chosen], formats


#: The figures a run can write (each as PNG and PDF), and the runs of its animations.
_FIGURES = ("loops", "fig6_histories", "fig9_histories", "table1_scaling", "table2", "fig15", "snapshots")
_FIGURES += tuple(f"curvature_{name}" for name in dict.fromkeys(r[1] for r in FIG6_RUNS + FIG9_RUNS))
_ANIMATIONS = tuple(f"gait{r[0]}_{r[1]}" for r in FIG6_RUNS + FIG9_RUNS)

#: Every name a run can write: the only files a later run removes (a manifest is a file anyone can
#: edit: it cannot make a run delete anything else).
OURS = frozenset(
    ["report.md", "report.html", "results.json"]
    + [f"figures/{stem}.{kind}" for stem in _FIGURES for kind in ("png", "pdf")]
    + [f"animations/{stem}.{kind}" for stem in _ANIMATIONS for kind in ("gif", "mp4")]
)


def check_folder(folder: Path, names: Sequence[str] = tuple(RESULTS), *, force: bool = False) -> set[str]:
    """Refuse a folder that cannot be written, that holds files :func:`reproduce` did not write, or an
    earlier reproduction with results that this one (``names``) does not make, unless ``force``; return
    the files an earlier run wrote there (to be replaced, or removed if this run does not write them)."""
    if not str(folder).strip():
        raise DataError("--out '': give a folder")
    check_folder_writable(folder, "--out")
    if not folder.exists():
        return set()
    manifest = folder / MANIFEST
    if manifest.exists() and not manifest.is_file():
        raise DataError(
            f"--out {str(folder)!r}: its {MANIFEST} is not a file: remove it, or choose another folder"
        )
    if manifest.is_file():
        try:
            earlier = json.loads(manifest.read_text())
            files, made = earlier["files"], earlier.get("results", list(RESULTS))
            if not isinstance(files, list) or not isinstance(made, list):
                raise TypeError
            if not all(isinstance(f, str) for f in files) or not all(isinstance(n, str) for n in made):
                raise TypeError
        except (ValueError, KeyError, TypeError, OSError, RecursionError):
            if not force:
                raise DataError(
                    f"--out {str(folder)!r}: its {MANIFEST} is unreadable: choose another folder, or --force"
                ) from None
            return set()
        dropped = [n for n in made if n not in names]
        if dropped and not force:
            raise DataError(
                f"--out {str(folder)!r} holds a reproduction with {', '.join(dropped)}, which this run "
                "does not make and would remove: choose another folder, add them to --only, or --force"
            )
        return {f for f in files if f in OURS}
    # empty folders hold nothing of anyone's (a failed run may leave its figures/ behind)
    others = sorted(
        p.name for p in folder.iterdir() if not (p.is_dir() and not p.is_symlink() and not any(p.iterdir()))
    )
    if others and not force:
        shown = ", ".join(others[:3]) + (", ..." if len(others) > 3 else "")
        raise DataError(
            f"--out {str(folder)!r} holds files purcell reproduce did not write ({shown}): choose an empty "
            "or new folder, or --force to write beside them"
        )
    return set()


def reproduce(
    folder: str | os.PathLike = "results",
    *,
    quick: bool = False,
    only: Sequence[str] | None = None,
    formats: Sequence[str] = FORMATS,
    force: bool = False,
    command: str = "purcell reproduce",
    progress: Callable[[str, float | None], None] | None = None,
) -> Reproduction:
    """Compute, draw and write the paper's simulation results into ``folder``.

    Parameters
    ----------
    folder : path, default "results"
        Created if missing. A folder holding files this function did not write is refused unless
        ``force``; one it wrote before is brought up to date (files it no longer writes are removed).
    quick : bool, default False
        Fewer points (Fig. 15, curvature maps, time samples, animation frames): for tests.
    only : sequence of str, optional
        Names of :data:`RESULTS` to make; default all.
    formats : sequence of {"md", "html"}
    force : bool, default False
    command : str
        The command line recorded in the note (a rerun of it gives the same files).
    progress : callable, optional
        ``progress(line, None)`` as each result starts, ``progress(line, seconds)`` as it ends.

    Returns
    -------
    Reproduction

    Raises
    ------
    DataError
        An unknown result or format, or a folder that is not this function's to write.
    """

    names, formats = check_selection(only, formats)
    if not isinstance(folder, str | os.PathLike) or not str(folder).strip():
        raise DataError(f"--out {folder!r}: give a folder")
    folder = Path(folder).expanduser()
    previous = check_folder(folder, names, force=force)
    settings = Settings.of(quick)
    say = progress or (lambda line, seconds: None)
    try:
        written, files, results = _made(names, formats, settings, command, say)
    except OSError as e:  # the staging folder: a full or unwritable TMPDIR
        where = getattr(e, "filename", None) or tempfile.gettempdir()
        raise DataError(f"cannot write the staging files in {str(where)!r}: {e.strerror or e}") from None
    try:
        _put(folder, written, previous - set(written))
    except OSError as e:
        where = getattr(e, "filename", None) or folder
        raise DataError(f"cannot write {str(where)!r}: {e.strerror or e}") from None
    return Reproduction(folder, files, results)


def _made(names, formats, settings, command, say) -> tuple[dict[str, bytes], tuple[str, ...], dict]:
    """Every result computed, drawn and written into a staging folder; the files' bytes, their names and
    the content of results.json."""
    from .. import __version__

    with _budget.steps_reported(), tempfile.TemporaryDirectory(prefix="purcell-reproduce-") as staging:
        stage = Path(staging)
        note = _Note(stage, settings)
        note.start(__version__, command, names)
        for i, name in enumerate(names, 1):
            say(f"[{i}/{len(names)}] {RESULTS[name]} ...", None)
            began = time.perf_counter()
            getattr(note, name)()
            say(f"[{i}/{len(names)}] {RESULTS[name]}", time.perf_counter() - began)
        note.finish(names)
        results = {"package_version": __version__, "command": command, "settings": asdict(settings)}
        results.update(note.results)
        written = dict(note.files)
        written["results.json"] = (json.dumps(results, indent=2) + "\n").encode()
        title = "Gutman & Or (2016), the simulations reproduced with purcell"
        if "md" in formats:
            written["report.md"] = doc.markdown(note.blocks).encode()
        if "html" in formats:
            written["report.html"] = doc.html_page(note.blocks, stage, title).encode()
        files = tuple(sorted(written))
        written[MANIFEST] = (json.dumps({"results": names, "files": list(files)}, indent=2) + "\n").encode()
    return written, files, results


def _put(folder: Path, written: dict[str, bytes], stale: set[str]) -> None:
    """Move every file into ``folder`` at once (:func:`purcell._output.write_files`), then remove the
    files of an earlier run that this one does not write (only names in :data:`OURS`).

    The manifest moves in with the others and lists the stale files too until they are gone, so that an
    interruption between the two steps leaves a folder the next run recognises and tidies. Targets that
    are not files are refused before anything moves; folders this run made are removed again if it
    fails."""
    stale = {n for n in stale if n in OURS}
    for name in set(written) | stale:
        target = folder / name
        for p in [*reversed(target.relative_to(folder).parents[:-1]), Path(name)]:
            if (folder / p).is_symlink():  # a link would carry the write, or a removal, out of the folder
                raise DataError(f"cannot write {str(folder / p)!r}: it is a symbolic link; remove it")
        if name in written and target.exists() and not target.is_file():
            raise DataError(f"cannot write {str(target)!r}: it is a folder, not a file")
    made = []
    try:
        for sub in sorted({(folder / n).parent for n in written}, key=lambda p: len(p.parts)):
            for p in [*reversed(sub.parents), sub]:
                if not p.exists():
                    p.mkdir()
                    made.append(p)
        listed = dict(written)
        listed[MANIFEST] = _manifest(written, stale)
        write_files([(folder / n, data) for n, data in listed.items()])
    except BaseException:
        for p in reversed(made):
            try:
                p.rmdir()
            except OSError:
                pass
        raise
    for name in sorted(stale):
        target = folder / name
        if target.is_file() and not target.is_symlink():
            target.unlink()
    for sub in (folder / "figures", folder / "animations"):
        if sub.is_dir() and not sub.is_symlink() and not any(sub.iterdir()):
            sub.rmdir()
    if stale:
        write_files([(folder / MANIFEST, written[MANIFEST])])


def _manifest(written: dict[str, bytes], stale: set[str]) -> bytes:
    """The manifest as it stands while ``stale`` files of an earlier run are still there."""
    record = json.loads(written[MANIFEST])
    record["files"] = sorted(set(record["files"]) | stale)
    return (json.dumps(record, indent=2) + "\n").encode()


def _settings_text(s: Settings, names: list[str]) -> str:
    """The settings that matter to the results made, in words."""
    parts = []
    if {"fig6", "fig9", "snapshots"} & set(names):
        parts.append(f"{s.history_samples} time samples per period")
    if "fig15" in names:
        parts.append(f"Fig. 15 at {s.fig15_points} amplitudes")
    if "curvature" in names:
        parts.append(f"curvature maps on {s.curvature_points} x {s.curvature_points} shapes")
    if "animations" in names:
        parts.append(f"{s.animation_frames} animation frames per period")
    parts.append(f"figures at {s.dpi} dpi; computed on the {s.backend} backend")
    return ", ".join(parts) + "."


def printed_value(v: float, digits: int = 4) -> str:
    """A value as the paper prints it: 4 significant figures, zero to rounding (below 1e-12) as 0."""
    return "0" if abs(v) < 1e-12 else f"{v:.{digits}g}"


def _order(p: float | None) -> str:
    return "cancels" if p is None else f"eps^{p:g}"


_COMPONENTS = (("x_over_l0", "x_f / l0"), ("y_over_l0", "y_f / l0"), ("theta", "theta_f (rad)"))

#: Each gait's main component in Table II: what its type moves (gait 3 mostly turns).
_MAIN = (("1", "x_over_l0", "x"), ("2", "y_over_l0", "y"), ("3", "theta", "theta"), ("4", "x_over_l0", "x"))


class _Note:
    """The note under construction: its blocks, its files (name -> bytes) and its results.json parts."""

    def __init__(self, stage: Path, settings: Settings) -> None:
        self.stage, self.settings = stage, settings
        self.blocks: list[doc.Block] = []
        self.files: dict[str, bytes] = {}
        self.results: dict = {}
        self._runs: tuple[_results.Run, ...] | None = None

    # ---- plumbing ------------------------------------------------------------------------------

    def _figure(self, fig, stem: str, caption: str) -> None:
        from ._figures import save_figure

        (self.stage / "figures").mkdir(exist_ok=True)
        for path in save_figure(fig, self.stage / "figures", stem, dpi=self.settings.dpi):
            self.files[f"figures/{path.name}"] = path.read_bytes()
        self.blocks.append(doc.Image(f"figures/{stem}.png", caption))

    def _section(self, title: str, *paragraphs: str) -> None:
        self.blocks.append(doc.Heading(2, title))
        self.blocks.extend(doc.Paragraph(p) for p in paragraphs)

    def runs(self) -> tuple[_results.Run, ...]:
        """The runs of Figs. 6 and 9 (gaits 1-5 on their swimmers), computed once for every result."""
        if self._runs is None:
            self._runs = _results.runs(FIG6_RUNS + FIG9_RUNS, samples=self.settings.history_samples)
        return self._runs

    # ---- the note ------------------------------------------------------------------------------

    def start(self, version: str, command: str, names: list[str]) -> None:
        s = self.settings
        self.blocks += [
            doc.Heading(1, "Gutman & Or (2016), the simulations reproduced"),
            doc.Paragraph(
                f"Every number and figure below was computed by purcell {version} through its public API, "
                f'by `{command}`; rerunning it writes the same files. Where Gutman & Or, "Symmetries and '
                "gaits for Purcell's three-link microswimmer model\" (IEEE Trans. Robotics, 2016), print "
                "numbers (Tables I and II), ours stand beside them; the figures are drawn to be set beside "
                "the paper's, whose plotted values are not printed. The model, its signs and presets are "
                "the project's "
                "docs/model.md; the conventions docs/conventions.md."
            ),
            doc.Paragraph(
                "Conventions chosen where the paper leaves room: resistive force theory with the `uniform` "
                "drag of the prototype (one tangential coefficient for every link, from the middle link's "
                "`ln(l/a)`, and `c_n = 2 c_t`); the rectilinear gaits give each edge equal time; the head "
                "sphere of `sperm` (radius 2.1 cm touching the free end of link 1) and the body sphere of "
                "`chlamy` (radius `l0/sqrt 2`, through both joints, in place of the middle link's drag) are "
                "our readings of the paper's figures; gait 4 is two triangles through the origin, not the "
                "paper's exact Fig. 9(a) loop, which its text does not give. Lengths are in units of the "
                "middle link `l0`, angles in radians unless marked deg, times in seconds."
            ),
            doc.Bullets(
                (
                    f"Contents: {', '.join(RESULTS[n] for n in names)}.",
                    f"Settings: {'quick (fewer points: for tests)' if s.quick else 'full'}; "
                    + _settings_text(s, names),
                )
            ),
        ]

    def loops(self) -> None:
        from ._figures import figure_loops

        shown = _results.loops()
        self._section(
            "The five gait types",
            "Each gait is built from one sub-path `gamma1` (drawn thick) and its reflections: `F1` through "
            "the origin, `F2` in the line `phi1 = phi2`, their product `F1F2` in `phi1 = -phi2`, and the "
            "time reversal `F3` (docs/model.md §6). The sub-paths were found on the loops by "
            "`purcell.analysis.gait_structures`, not read from the presets' definitions.",
        )
        self._figure(
            figure_loops([(lp.number, lp.path, lp.structure) for lp in shown]),
            "loops",
            "Gaits 1-5 in the joint-angle plane (phi0 = 55, 65, 50, 50, 50 deg), gamma1 highlighted, "
            "with the reflection axes of each type (the paper's Figs. 1b, 5, 8b and 8d).",
        )
        rows = []
        for lp in shown:
            s = lp.structure
            start = ", ".join(printed_value(math.degrees(v), 3) for v in s.start)
            end = ", ".join(printed_value(math.degrees(v), 3) for v in s.end)
            runs = f"({start}) to ({end}) deg" if start != end else f"a closed loop through ({start}) deg"
            rows.append((str(lp.number), s.needs, runs, s.as_dict()["net_motion"]))
        self.blocks.append(doc.Table(("gait", "swimmer needs", "gamma1 runs", "net motion"), tuple(rows)))
        self.results["loops"] = [lp.record() for lp in shown]

    def _histories(self, key: str, numbers: tuple[int, ...], title: str, caption: str, text: str) -> None:
        from ._figures import figure_histories

        shown = [r for r in self.runs() if r.number in numbers]
        self._section(title, text)
        fig = figure_histories([(r.number, r.swimmer, r.path, r.trajectory) for r in shown], title=title)
        self._figure(fig, f"{key}_histories", caption)
        rows = []
        for r in shown:
            final = r.record()["final"]
            rows.append(
                (str(r.number), r.swimmer_name, f"{r.phi0_deg:g}", f"{r.trajectory.period:g}")
                + tuple(printed_value(final[c]) for c, _ in _COMPONENTS)
            )
        header = ("gait", "swimmer", "phi0 (deg)", "T (s)") + tuple(label for _, label in _COMPONENTS)
        self.blocks.append(doc.Table(header, tuple(rows)))
        self.results[key] = [r.record() for r in shown]

    def fig6(self) -> None:
        self._histories(
            "fig6",
            (1, 2, 3),
            "Time histories of gaits 1-3 (Fig. 6)",
            "x / l0, y / l0 and theta over one period of gaits 1-3 on the prototype (`paper`), "
            "phi0 = 55, 65, 50 deg, T = 4, 8, 8 s, final values annotated (the paper's Fig. 6).",
            "Gaits 1-3 on the prototype over one period, at the amplitudes and periods of the paper's "
            "Fig. 6 (the net motion of a period does not depend on the period). The end points are Table "
            "II's simulation row: "
            "gait 1 moves along its axis only, gait 2 sideways only, gait 3 mostly turns, as the "
            "reflection structures of the previous section say they must.",
        )

    def fig9(self) -> None:
        intrusion = [r.sphere_intrusion() for r in self.runs() if r.number == 5][0]
        sphere = ""
        if intrusion is not None and intrusion[0] > 0:
            sphere = (
                " On `chlamy` the sphere passes through both joints, and at 80 deg an outer link lies "
                "partly "
                f"inside it for {100 * intrusion[0]:.0f}% of the period (a link's closest point "
                f"{intrusion[1]:.2f} of the radius from the sphere's centre): the model, like the paper's, "
                "neglects contact and hydrodynamic interaction between bodies, and purcell's collision "
                "check compares links with links only."
            )
        self._histories(
            "fig9",
            (4, 5),
            "Time histories of gaits 4 and 5 (Fig. 9)",
            "x / l0, y / l0 and theta over one period of gait 4 on `sperm` (phi0 = 60 deg) and gait 5 on "
            "`chlamy` (phi0 = 80 deg), T = 8 s, final values annotated (the paper's Fig. 9).",
            "Gait 4 on the head-sphere swimmer (axial symmetry only) and gait 5 on the body-sphere swimmer "
            "(front-back symmetry only), at the paper's phi0 = 60 and 80 deg: each cancels the rotation of "
            "a period, as Theorems 1-2 say for "
            "its type, and moves in both x and y. The paper gives no period for Fig. 9: T = 8 s is ours "
            "(the net motion of a period does not depend on it). Our gait-4 loop is not the paper's "
            "(see the introduction), so its values are not the paper's either." + sphere,
        )

    def table1(self) -> None:
        from ._figures import figure_scaling

        rows = _results.table1()
        self._section(
            "Small-amplitude scaling (Table I, Theorems 5-6)",
            "Each gait scaled to amplitude eps (phi0 in rad) on a swimmer of exactly the symmetry class "
            "its Table I row assumes: gaits 1-3 on `paper`, gait 4 on `sperm`, gait 5 on `chlamy`. "
            "Measured: the slope of a least-squares line through log |value| against log eps over "
            f"{len(rows[0].result.amplitudes)} amplitudes spaced evenly in log from eps = "
            f"{rows[0].result.amplitudes[0]:.3g} to {rows[0].result.amplitudes[-1]:.3g} rad "
            f"({math.degrees(rows[0].result.amplitudes[0]):.2g} to "
            f"{math.degrees(rows[0].result.amplitudes[-1]):.3g} deg), leaving out values within 100 times "
            "their rounding floor (± one standard error; 'points' counts the values fitted). Predicted: the "
            "leading term `c eps^p` of the "
            "Taylor expansion of the connection about the straight shape composed through the gait's "
            "reflection structure (eqs. (26)-(29); `c` in `l0` or rad). The last column is the paper's "
            "Table I; our presets start at the straight shape, so gait 4's y is of its order eps^5.",
        )
        table = []
        for row in rows:
            rec = row.record()
            for c in ("x", "y", "theta"):
                e = rec[c]
                points = ""
                if e["measured"] is None:
                    measured = "0 to rounding" if e["vanishes"] else "not measurable"
                else:
                    err = e["measured_error"]
                    measured = f"{e['measured']:.3f}" + ("" if err is None else f" ± {err:.1g}")
                points = "" if e["points"] is None else str(e["points"])
                predicted = (
                    "cancels" if e["predicted"] is None else f"{e['coefficient']:.4g} eps^{e['predicted']}"
                )
                paper = _order(e["table_i"])
                if row.number == 4 and c == "y":
                    paper = "eps^3 (eps^5 if Phi(0) = 0)"
                table.append((str(row.number), row.swimmer_name, c, measured, points, predicted, paper))
        self.blocks.append(
            doc.Table(
                ("gait", "swimmer", "component", "measured slope", "points", "predicted", "Table I"),
                tuple(table),
            )
        )
        self._figure(
            figure_scaling([(r.number, r.result, r.prediction) for r in rows]),
            "table1_scaling",
            "|x_f| / l0, |y_f| / l0, |theta_f| against eps on log-log axes: the values (hollow: left out, "
            "within their rounding floor), the fitted power laws (solid), the predicted c eps^p (pale "
            "bands) and Table I's slopes (dashed).",
        )
        self.results["table1"] = {str(r.number): r.record() for r in rows}

    def table2(self) -> None:
        from ._figures import figure_table2

        table = _results.table2(backend=BACKEND)
        self._section(
            "Net motion per period (Table II)",
            "One period from the start of each preset; gaits 1-3 on `paper` at phi0 = 55, 65, 50 deg, "
            "gait 4 on `asymmetric` (l1 = 10.5 cm) at 50 deg. 'agrees' means our value, rounded to the "
            "table's 4 significant figures, is the printed one in magnitude. The experiment's rows are "
            "the robot's (mean ± standard deviation over its periods); the last column says how many of "
            "its standard deviations our simulation lies from its mean.",
        )
        rows = []
        for key, entry in table.items():
            name, number, phi0, _ = TABLE2_SETTINGS[key]
            for c, label in _COMPONENTS:
                mean, std = entry["experiment"][c]
                rows.append(
                    (
                        str(number),
                        f"{name}, {phi0:g} deg",
                        label,
                        printed_value(entry["ours"][c]),
                        printed_value(entry["paper"][c]),
                        "yes" if entry["agrees"][c] else "no",
                        f"{mean:g} ± {std:g}",
                        f"{entry['sigmas'][c]:.1f}",
                    )
                )
        header = (
            "gait",
            "swimmer",
            "component",
            "ours",
            "paper (simulation)",
            "agrees",
            "experiment",
            "sigmas",
        )
        self.blocks.append(doc.Table(header, tuple(rows)))
        agree = [k for k in ("1", "2", "3") if all(table[k]["agrees"].values())]
        g4 = table["4"]["ours"]
        self.blocks.append(
            doc.Bullets(
                (
                    f"Gaits {', '.join(agree)} agree with the paper's simulation to every printed digit."
                    if agree
                    else "Gaits 1-3 do not all agree with the paper's simulation: see the table.",
                    "Gait 3: our y is negative, the table prints it positive; no reflection, swap or "
                    "reversal of the loop gives (+, +, +) in the conventions of docs/model.md (those of the "
                    "paper's text), so the table's sign follows a convention the text does not state. "
                    "Magnitudes are compared.",
                    f"Gait 4: ours gives x / l0 = {printed_value(g4['x_over_l0'])}, y / l0 = "
                    f"{printed_value(g4['y_over_l0'])} against the paper's "
                    f"{printed_value(table['4']['paper']['x_over_l0'])} and "
                    f"{printed_value(table['4']['paper']['y_over_l0'])}: our "
                    "preset is two triangles through the origin, not the paper's exact skewed "
                    "figure-eight of Fig. 9(a), which its text does not give. The value is shown as ours, "
                    "not tuned to the paper's.",
                    "Our simulation lies "
                    + ", ".join(
                        f"{table[k]['sigmas'][main]:.1f} (gait {k}, {label})" for k, main, label in _MAIN
                    )
                    + " of the experiment's standard deviations from its mean in each gait's main "
                    "component (magnitudes, as the table prints them).",
                )
            )
        )
        self._figure(
            figure_table2(table),
            "table2",
            "Table II: our simulation beside the paper's simulation and the experiment (error bars: one "
            "standard deviation), magnitudes of x_f / l0, y_f / l0 and theta_f.",
        )
        self.results["table2"] = {k: e["ours"] for k, e in table.items()}
        self.results["table2_comparison"] = table

    def fig15(self) -> None:
        from .._batch import amplitude_sweep
        from .._presets import swimmer_preset
        from ._figures import figure_fig15

        result = _results.fig15(points=self.settings.fig15_points, backend=BACKEND)
        steps = [20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0]
        paper = swimmer_preset("paper")
        at_steps = amplitude_sweep(paper, 1, np.radians(steps), backend=BACKEND)[:, 0] / paper.l0
        clash = "no collision" if result.clash is None else f"{math.degrees(result.clash):.1f} deg"
        reversal = "none" if result.reversal is None else f"{math.degrees(result.reversal):.1f} deg"
        self._section(
            "The square gait's amplitude (Fig. 15)",
            "Net forward motion per period of gait 1 on `paper` against phi0: over the paper's 20-50 deg, "
            "and over 1-180 deg. The links first collide at "
            f"phi0 = {clash} (they would pass through one another beyond it); below it the largest "
            f"forward motion is at phi0 = {math.degrees(result.peak):.1f} deg (x / l0 = "
            f"{printed_value(float(result.x_over_l0[result.phi0 == result.peak][0]))}), on a grid of "
            f"{self.settings.fig15_points} amplitudes. The direction reverses at {reversal}, beyond the "
            "collision, where the model still runs but the robot cannot go. The paper's Fig. 15 plots "
            "the 5 deg steps of its range beside the experiment without printing the values: the table "
            "gives ours, to set beside its figure.",
        )
        self.blocks.append(
            doc.Table(
                ("phi0 (deg)", "x_f / l0"),
                tuple((f"{a:g}", printed_value(float(x))) for a, x in zip(steps, at_steps)),
            )
        )
        self._figure(
            figure_fig15(result),
            "fig15",
            "Net forward motion per period of the square gait against phi0: the paper's range (left) and "
            "the whole range, with the first link collision, the maximum and the reversal marked (right).",
        )
        record = result.record()
        record["paper_steps"] = {"phi0_deg": steps, "x_over_l0": [float(x) for x in at_steps]}
        self.results["fig15"] = record

    def snapshots(self) -> None:
        from ._figures import figure_snapshots

        self._section(
            "The swimmers over a period",
            "Each gait on its swimmer (as in Figs. 6 and 9), drawn at the start and the end of one period "
            "and at the middles of its quarters (t = T/8, 3T/8, 5T/8, 7T/8: at the quarters themselves "
            "gaits 2 and 3 pass through the straight shape, and the outlines would coincide), with the "
            "path of the middle link's centre.",
        )
        runs = self.runs()
        self._figure(
            figure_snapshots([(r.number, r.swimmer, r.path, r.trajectory) for r in runs]),
            "snapshots",
            "Swimmer snapshots over one period in the x-y plane (lengths in l0), one panel per gait.",
        )

    def curvature(self) -> None:
        from ._figures import figure_curvature

        self._section(
            "Constraint curvature with the gaits",
            "The constraint curvature `F = dG + [G_1, G_2]` of each swimmer over the joint-angle plane: a "
            "small counter-clockwise loop enclosing area A around a shape moves the swimmer by about A F "
            "(body frame), so the maps show where a gait's loop gathers motion and where its lobes cancel.",
        )
        views = _results.curvature_views(self.runs(), points=self.settings.curvature_points)
        for view in views:
            numbers = ", ".join(str(n) for n, _ in view.gaits)
            self._figure(
                figure_curvature(view.curvature, list(view.gaits)),
                f"curvature_{view.swimmer_name}",
                f"Constraint curvature of `{view.swimmer_name}` (x, y in l0 per rad^2, theta in rad per "
                f"rad^2) with gait{'s' if len(view.gaits) > 1 else ''} {numbers} overlaid.",
            )

    def animations(self) -> None:
        import shutil

        from .._history import trajectory
        from ..plot._animation import animation_bytes
        from ..plot._paper import GAIT_COLORS

        kinds = ["gif"] + (["mp4"] if shutil.which("ffmpeg") else [])
        self._section(
            "Animations of gaits 1-5",
            "Like the paper's supplementary movies: the swimmer to scale with the trail of its middle "
            "link's centre, and the gait loop with the current shape marked, one period each. "
            "`purcell animate --swimmer S --gait G` makes one for any swimmer and gait."
            + ("" if "mp4" in kinds else " (MP4 files are written too where ffmpeg is installed.)"),
        )
        for r in self.runs():
            history = trajectory(
                r.swimmer,
                r.path,
                period=r.trajectory.period,
                periods=1,
                samples=self.settings.animation_frames,
            )
            for kind in kinds:
                name = f"animations/gait{r.number}_{r.swimmer_name}.{kind}"
                self.files[name] = animation_bytes(
                    r.swimmer,
                    r.path,
                    history,
                    kind=kind,
                    color=GAIT_COLORS[r.number],
                    title=f"gait {r.number} on swimmer '{r.swimmer_name}', phi0 = {r.phi0_deg:g} deg",
                )
            gif = f"animations/gait{r.number}_{r.swimmer_name}.gif"
            (self.stage / "animations").mkdir(exist_ok=True)
            (self.stage / gif).write_bytes(self.files[gif])
            self.blocks.append(
                doc.Image(
                    gif, f"Gait {r.number} on `{r.swimmer_name}` at phi0 = {r.phi0_deg:g} deg, one period."
                )
            )
        self.results["animations"] = sorted(n for n in self.files if n.startswith("animations/"))

    def finish(self, names: list[str]) -> None:
        keys = [f"`{n}`" for n in names if n in self.results]
        where = (
            ["the figures are in `figures/` as PNG and PDF"]
            if any(n.startswith("figures/") for n in self.files)
            else []
        )
        if "animations" in names:
            where.append("the animations in `animations/`")
        self.blocks += [
            doc.Heading(2, "Files"),
            doc.Paragraph(
                "`results.json` holds every number above at full precision"
                + (f" ({', '.join(keys)})" if keys else "")
                + ", with the settings and the package version"
                + (f"; {', '.join(where)}." if where else ".")
            ),
        ]
