"""axlelife: axle-box bearing life of high-speed trains, from Python.

The functions are the CLI's commands (``axlelife run``, ``plan``, ``check``, ``diff``,
``simulate``, ``wheel``, ``uncertainty``) computed by the same library code: the results hold
the JSON the CLI writes (``.json``, a dict), its tables as polars DataFrames, and
``.write(dir)`` writes the CLI's files byte for byte. Errors are exceptions
(:class:`InputError` with ``file``, ``line``, ``column``, ``field``, ``value``); long calls
release the GIL, show progress, and stop on Ctrl-C (``KeyboardInterrupt``) with the cache
left consistent. See docs/python.md.
"""

from __future__ import annotations

import html as _html
import io
import json as _json
import os
import sys
import warnings as _warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Callable, Optional, Sequence, Union

import polars as pl

from . import _axlelife as _native
from ._errors import Error, FileError, InputError, NumericalError, RuleFailed

__all__ = [
    "run",
    "plan",
    "check",
    "diff",
    "simulate",
    "wheel",
    "uncertainty",
    "read_report",
    "Report",
    "Plan",
    "Verdict",
    "Diff",
    "Simulation",
    "WheelSpectrum",
    "Uncertainty",
    "Error",
    "InputError",
    "FileError",
    "NumericalError",
    "RuleFailed",
    "AxlelifeWarning",
    "__version__",
]

__version__: str = _native.__version__

#: A route or case: a built-in name or a path, YAML text, or a dict (the file's content).
Source = Union[str, "os.PathLike[str]", Mapping[str, Any]]
#: ``progress``: ``True`` a bar on stderr (also in a notebook), ``False``/``None`` nothing, or
#: a callable ``f(done, total, fraction)`` called from the calling thread.
ProgressArg = Union[bool, None, Callable[[int, int, float], Any]]
PathArg = Union[str, "os.PathLike[str]"]


class AxlelifeWarning(UserWarning):
    """A warning about the inputs (as the CLI's ``warning:`` lines)."""


def _source(x: Source) -> tuple[str, Optional[str]]:
    """(text or name/path, origin): a dict or YAML text is validated as a file named by origin."""
    if isinstance(x, Mapping):
        # JSON is YAML: the dict is validated by the same parser, one field per line.
        return _json.dumps(x, indent=2, ensure_ascii=False), "<dict>"
    if isinstance(x, os.PathLike):
        return os.fspath(x), None
    if isinstance(x, str):
        if "\n" in x or x.lstrip().startswith("{"):
            return x, "<string>"
        return x, None
    raise TypeError(f"expected a path, a YAML string or a dict, got {type(x).__name__}")


def _path(p: Optional[PathArg]) -> Optional[str]:
    return None if p is None else os.fspath(p)


class _Bar:
    """A text progress bar on stderr, redrawn in place (``\\r``; works in Jupyter too)."""

    def __init__(self, what: str) -> None:
        self.what = what
        self.drawn = False

    def __call__(self, done: int, total: int, fraction: float) -> None:
        width = 30
        f = min(max(fraction, 0.0), 1.0)
        filled = int(round(f * width))
        count = f" {done}/{total} {self.what}s" if total > 1 or self.what != "simulation" else ""
        bar = "=" * filled + " " * (width - filled)
        sys.stderr.write(f"\r[{bar}] {100 * f:5.1f} %{count}")
        sys.stderr.flush()
        self.drawn = True

    def close(self) -> None:
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _with_progress(progress: ProgressArg, what: str, call: Callable[[Any], Any]) -> Any:
    if progress is True:
        bar = _Bar(what)
        try:
            return call(bar)
        finally:
            bar.close()
    if progress is False or progress is None:
        return call(None)
    if callable(progress):
        return call(progress)
    raise TypeError("progress must be True, False, None or a callable f(done, total, fraction)")


def _frame(parquet: bytes) -> pl.DataFrame:
    return pl.read_parquet(io.BytesIO(parquet))


def _write(native: Any, dir: PathArg) -> Path:
    native.write(os.fspath(dir))
    return Path(dir)


def _fmt(x: Optional[float], digits: int = 3) -> str:
    return "–" if x is None else f"{x:.{digits}e}"


class _Result:
    """What every result holds: the native object and its JSON (the CLI's file or the JSON
    the command prints), parsed once."""

    def __init__(self, native: Any) -> None:
        self._native = native
        self._json: Optional[dict[str, Any]] = None

    @property
    def json(self) -> dict[str, Any]:
        """The result's JSON as a dict: the file the CLI writes (``report.json``, ``plan.json``,
        ``summary.json``, ``uncertainty.json``) or what ``--format json`` prints (``check``,
        ``diff``, ``wheel``); the text is :meth:`json_text`."""
        if self._json is None:
            self._json = _json.loads(self._native.json_text())
        return self._json

    def json_text(self) -> str:
        """The JSON exactly as the CLI writes or prints it."""
        return self._native.json_text()


class Report(_Result):
    """A route report (``axlelife run``): ``report.json`` as ``.json`` and its tables."""

    @property
    def bearings(self) -> pl.DataFrame:
        """``bearings.parquet``: one row per bearing (lives, equivalent loads)."""
        return _frame(self._native.table("bearings"))

    @property
    def rows(self) -> pl.DataFrame:
        """``rows.parquet``: one row per bearing row."""
        return _frame(self._native.table("rows"))

    @property
    def conditions(self) -> pl.DataFrame:
        """``conditions.parquet``: one row per simulated condition."""
        return _frame(self._native.table("conditions"))

    @property
    def exceedance(self) -> pl.DataFrame:
        """``exceedance.parquet``: the load exceedance tables."""
        return _frame(self._native.table("exceedance"))

    @property
    def headline(self) -> dict[str, Any]:
        """Route, worst bearing with ``l10_km``/``l10_years``, conditions simulated/cached."""
        return dict(self._native.headline())

    @property
    def verdict(self) -> Optional["Verdict"]:
        """The rules' outcome when ``run`` had ``rules``."""
        v = self._native.verdict()
        return None if v is None else Verdict(v)

    @property
    def warnings(self) -> list[str]:
        """The inputs' warnings (``file:line:column: text``)."""
        return list(self._native.warnings())

    def markdown(self) -> str:
        """``report.md``."""
        return self._native.markdown()

    def html(self) -> str:
        """``report.html`` (a whole page)."""
        return self._native.html()

    def write(self, dir: PathArg) -> Path:
        """Write report.json, report.md, report.html and the tables (CSV, Parquet) into
        ``dir`` (created if missing), as ``axlelife run --out dir``."""
        return _write(self._native, dir)

    def _repr_html_(self) -> str:
        h = self.headline
        v = self.verdict
        rules = "" if v is None else f"<p>{_html.escape(v.summary_line())}</p>"
        return (
            f"<div><h3>Route assessment: {_html.escape(h['route'])}</h3>"
            f"<p>worst bearing <b>{_html.escape(h['worst_bearing'])}</b>: L10 = "
            f"{_fmt(h['l10_km'])} km ({h['l10_years']:.1f} years); {h['conditions']} conditions "
            f"({h['simulated']} simulated, {h['from_cache']} from the cache)</p>"
            f"{rules}{self._native.plots_html()}</div>"
        )

    def __repr__(self) -> str:
        h = self.headline
        return f"<axlelife.Report {h['route']}: worst {h['worst_bearing']} L10 {_fmt(h['l10_km'])} km>"


class Verdict(_Result):
    """Acceptance rules against a report (``axlelife check``)."""

    @property
    def exit_code(self) -> int:
        """The CLI's exit code: 0 no error-severity rule fails, 1 one does."""
        return int(self._native.exit_code())

    @property
    def passed(self) -> bool:
        """Whether every error-severity rule passes (warnings allowed)."""
        return self.exit_code == 0

    @property
    def checks(self) -> list[dict[str, Any]]:
        """Every check (rule × scope) with its verdict."""
        return list(self.json.get("checks", []))

    def text(self) -> str:
        """The CLI's rule table."""
        return self._native.text()

    def markdown(self) -> str:
        return self._native.markdown()

    def junit_xml(self) -> str:
        """JUnit XML, as ``--junit`` writes it."""
        return self._native.junit_xml()

    def summary_line(self) -> str:
        n = len(self.checks)
        failed = sum(1 for c in self.checks if c.get("verdict") == "fail")
        return f"rules: {n} checks, {failed} failed ({'pass' if self.passed else 'FAIL'})"

    def _repr_html_(self) -> str:
        return f"<pre>{_html.escape(self.text())}</pre>"

    def __repr__(self) -> str:
        return f"<axlelife.Verdict {self.summary_line()}>"


class Plan(_Result):
    """A reprofiling-interval plan (``axlelife plan``)."""

    @property
    def intervals(self) -> pl.DataFrame:
        """``plan.parquet``: one row per interval."""
        return _frame(self._native.table())

    @property
    def recommended_interval_km(self) -> Optional[float]:
        return self.json.get("recommended_interval_km")

    @property
    def exit_code(self) -> int:
        """0 with a recommendation, 1 when no interval passes (the CLI's exit code)."""
        return int(self._native.exit_code())

    def markdown(self) -> str:
        return self._native.markdown()

    def html(self) -> str:
        return self._native.html()

    def write(self, dir: PathArg) -> Path:
        """Write plan.json, plan.md, plan.html, plan.csv and plan.parquet into ``dir``."""
        return _write(self._native, dir)

    def _repr_html_(self) -> str:
        j = self.json
        return (
            f"<div><h3>Interval plan: {_html.escape(str(j.get('route')))}</h3>"
            f"<p>{_html.escape(str(j.get('recommendation')))}</p>"
            f"{self.intervals._repr_html_()}</div>"
        )

    def __repr__(self) -> str:
        return f"<axlelife.Plan recommended {self.recommended_interval_km} km>"


class Diff(_Result):
    """Two reports compared per bearing and row (``axlelife diff``)."""

    @property
    def exit_code(self) -> int:
        """0, or 1 when an ``l10_km`` dropped by more than ``max_l10_drop_pct``."""
        return int(self._native.exit_code())

    def text(self) -> str:
        return self._native.text()

    def markdown(self) -> str:
        return self._native.markdown()

    def junit_xml(self) -> str:
        return self._native.junit_xml()

    def _repr_html_(self) -> str:
        return f"<pre>{_html.escape(self.text())}</pre>"


class Simulation(_Result):
    """One simulated case (``axlelife simulate``): summary and histories."""

    @property
    def histories(self) -> pl.DataFrame:
        """``histories.parquet``: ``time_s`` and the recorded channels."""
        return _frame(self._native.histories())

    @property
    def line(self) -> str:
        """The CLI's one-line result."""
        return self._native.line()

    @property
    def warnings(self) -> list[str]:
        return list(self._native.warnings())

    def write(self, dir: PathArg) -> Path:
        """Write summary.json and histories.parquet into ``dir``."""
        return _write(self._native, dir)

    def _repr_html_(self) -> str:
        return f"<div><h3>Simulation</h3><p>{_html.escape(self.line)}</p>{_svg_lines(self.histories)}</div>"


class WheelSpectrum(_Result):
    """The order spectrum of measured wheels (``axlelife wheel``)."""

    @property
    def orders(self) -> pl.DataFrame:
        """One row per wheel and order of the spectrum."""
        rows = [
            {"wheel": w["wheel"], **{k: o.get(k) for k in _ORDER_COLUMNS}}
            for w in self.json["wheels"]
            for o in w["orders"]
        ]
        return pl.DataFrame(rows, schema=_ORDER_SCHEMA)

    def text(self) -> str:
        return self._native.text()

    def svg(self) -> str:
        """The plot ``--plot FILE.svg`` writes."""
        return self._native.svg()

    def write(self, dir: PathArg) -> Path:
        """Write wheel.json (the ``--json`` output) and wheel.svg (the ``--plot`` file)."""
        return _write(self._native, dir)

    def _repr_html_(self) -> str:
        return f"<div><h3>Wheel order spectrum: {_html.escape(self.json['file'])}</h3>{self.svg()}</div>"


_ORDER_COLUMNS = ["order", "wavelength_mm", "amplitude_um", "phase_deg", "polygon_phase_deg", "level_db"]
_ORDER_SCHEMA = {
    "wheel": pl.String,
    "order": pl.Int64,
    "wavelength_mm": pl.Float64,
    "amplitude_um": pl.Float64,
    "phase_deg": pl.Float64,
    "polygon_phase_deg": pl.Float64,
    "level_db": pl.Float64,
}


class Uncertainty(_Result):
    """An uncertainty study (``axlelife uncertainty``)."""

    def markdown(self) -> str:
        return self._native.markdown()

    def html(self) -> str:
        return self._native.html()

    def write(self, dir: PathArg) -> Path:
        """Write uncertainty.json, uncertainty.md, uncertainty.html and ``samples/`` (every
        sample's report) into ``dir``."""
        return _write(self._native, dir)

    def _repr_html_(self) -> str:
        j = self.json
        return (
            f"<div><h3>Uncertainty study: {_html.escape(str(j.get('route')))}</h3>"
            f"<p>{j.get('samples')} samples ({_html.escape(str(j.get('method')))})</p>"
            f"<pre>{_html.escape(self.markdown())}</pre></div>"
        )


def _svg_lines(df: pl.DataFrame, width: int = 640, height: int = 200) -> str:
    """A small inline SVG of the first recorded channel against time (for notebooks)."""
    if df.width < 2 or df.height < 2:
        return ""
    t, y = df.get_column("time_s").to_list(), df.get_column(df.columns[1]).to_list()
    t0, t1, y0, y1 = min(t), max(t), min(y), max(y)
    sx = (width - 20) / ((t1 - t0) or 1.0)
    sy = (height - 20) / ((y1 - y0) or 1.0)
    step = max(1, len(t) // 2000)
    pts = " ".join(
        f"{10 + (a - t0) * sx:.1f},{height - 10 - (b - y0) * sy:.1f}"
        for a, b in zip(t[::step], y[::step])
    )
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}">'
        f'<polyline fill="none" stroke="steelblue" points="{pts}"/>'
        f'<text x="12" y="14" font-size="12">{_html.escape(df.columns[1])}</text></svg>'
    )


def _warn(lines: Sequence[str]) -> None:
    for w in lines:
        _warnings.warn(w, AxlelifeWarning, stacklevel=3)


def run(
    route: Source,
    *,
    rules: Optional[str] = None,
    cache_dir: Optional[PathArg] = None,
    threads: Optional[int] = None,
    out: Optional[PathArg] = None,
    progress: ProgressArg = True,
    no_cache: bool = False,
) -> Report:
    """Route assessment, as ``axlelife run ROUTE``.

    ``route``: a built-in name, a path, YAML text or a dict. ``rules``: check the report
    against these acceptance rules (path or built-in name; the verdicts go into the report,
    ``Report.verdict``). ``cache_dir``: the condition cache (default ``.axlelife-cache``, as
    the CLI); ``no_cache`` neither reads nor writes it. ``out``: also write the report folder.
    Raises :class:`InputError` before any simulation on bad input.
    """
    src, origin = _source(route)
    native = _with_progress(
        progress,
        "condition",
        lambda cb: _native.run(
            src,
            origin,
            rules=rules,
            cache_dir=_path(cache_dir),
            no_cache=no_cache,
            threads=threads,
            out=_path(out),
            progress=cb,
        ),
    )
    r = Report(native)
    _warn(r.warnings)
    return r


def plan(
    route: Source,
    *,
    rules: str,
    intervals_km: Union[None, str, Sequence[float]] = None,
    from_measured: Optional[PathArg] = None,
    costs: Optional[str] = None,
    cache_dir: Optional[PathArg] = None,
    threads: Optional[int] = None,
    out: Optional[PathArg] = None,
    interval_reports: bool = False,
    progress: ProgressArg = True,
    no_cache: bool = False,
) -> Plan:
    """Maintenance planning, as ``axlelife plan ROUTE --rules RULES``.

    ``intervals_km``: ``"START..END:STEP"``, ``"a,b,c"`` or a list of km (default
    ``50000..300000:25000``). ``from_measured``: start from measured wheels (CSV). ``costs``:
    a costs file or built-in name (``example-costs``). ``interval_reports`` (with ``out``):
    each interval's full report into ``out/intervals/<km>/``.
    """
    if intervals_km is not None and not isinstance(intervals_km, str):
        intervals_km = ",".join(repr(float(x)) for x in intervals_km)
    src, origin = _source(route)
    return Plan(
        _with_progress(
            progress,
            "condition",
            lambda cb: _native.plan(
                src,
                origin,
                rules=rules,
                intervals_km=intervals_km,
                from_measured=_path(from_measured),
                costs=costs,
                cache_dir=_path(cache_dir),
                no_cache=no_cache,
                threads=threads,
                out=_path(out),
                interval_reports=interval_reports,
                progress=cb,
            ),
        )
    )


def uncertainty(
    route: Source,
    samples: int = 32,
    *,
    method: str = "lhs",
    seed: Optional[int] = None,
    seeds_per_condition: Optional[int] = None,
    rules: Optional[str] = None,
    cache_dir: Optional[PathArg] = None,
    threads: Optional[int] = None,
    out: Optional[PathArg] = None,
    progress: ProgressArg = True,
    no_cache: bool = False,
) -> Uncertainty:
    """Uncertainty study, as ``axlelife uncertainty ROUTE --samples N``: the route at every
    sample of a seeded Latin hypercube (``method="lhs"``) or Saltelli design (``"sobol"``, N(d +
    2) runs with Sobol' indices) over its ``uncertainty:`` inputs; with ``rules``, the rules
    judged over the samples (``quantile:``, ``min_pass_probability:``);
    ``seeds_per_condition`` as ``--seeds-per-condition`` (default: the route's)."""
    src, origin = _source(route)
    return Uncertainty(
        _with_progress(
            progress,
            "condition",
            lambda cb: _native.uncertainty(
                src,
                origin,
                samples=samples,
                method=method,
                seed=seed,
                seeds_per_condition=seeds_per_condition,
                rules=rules,
                cache_dir=_path(cache_dir),
                no_cache=no_cache,
                threads=threads,
                out=_path(out),
                progress=cb,
            ),
        )
    )


ReportArg = Union[Report, PathArg]


def _report(r: ReportArg) -> Any:
    if isinstance(r, Report):
        return r._native
    return os.fspath(r)


def check(
    report: ReportArg,
    rules: str,
    *,
    baseline: Optional[ReportArg] = None,
    raise_on_fail: bool = False,
) -> Verdict:
    """Acceptance rules against a report, as ``axlelife check --rules RULES REPORT``.

    ``report``/``baseline``: a :class:`Report` or a ``report.json`` path; ``report`` may also
    be an uncertainty study's ``uncertainty.json`` path, whose samples' reports the rules are
    judged over (``quantile:``, ``min_pass_probability:``; no baseline). With
    ``raise_on_fail``, a failed error-severity rule raises :class:`RuleFailed` (the CLI's
    exit 1); otherwise see ``Verdict.passed``.
    """
    v = Verdict(
        _native.check(_report(report), rules, baseline=None if baseline is None else _report(baseline))
    )
    if raise_on_fail and not v.passed:
        raise RuleFailed(v.summary_line() + "\n" + v.text(), v)
    return v


def diff(base: ReportArg, new: ReportArg, max_l10_drop_pct: Optional[float] = None) -> Diff:
    """Two reports compared per bearing and row, as ``axlelife diff BASE NEW``."""
    return Diff(_native.diff(_report(base), _report(new), max_l10_drop_pct))


def simulate(
    case: Source,
    *,
    duration_s: Optional[float] = None,
    seed: Optional[int] = None,
    step_check: bool = False,
    out: Optional[PathArg] = None,
    progress: ProgressArg = True,
) -> Simulation:
    """One simulation case, as ``axlelife simulate CASE``: a built-in case name
    (``wheelset-smooth``, ``paper-combined``, …), a path, YAML text or a dict.

    Ctrl-C returns at once; the abandoned simulation finishes in the background and writes
    nothing (the integrator has no stop point).
    """
    src, origin = _source(case)
    native = _with_progress(
        progress,
        "simulation",
        lambda cb: _native.simulate(
            src,
            origin,
            duration_s=duration_s,
            seed=seed,
            step_check=step_check,
            out=_path(out),
            progress=cb,
        ),
    )
    s = Simulation(native)
    _warn(s.warnings)
    return s


def wheel(
    path: PathArg,
    *,
    wheel_diameter_mm: Optional[float] = None,
    max_order: Optional[int] = None,
) -> WheelSpectrum:
    """The order spectrum of measured wheel out-of-roundness, as ``axlelife wheel FILE``."""
    return WheelSpectrum(
        _native.wheel(os.fspath(path), wheel_diameter_mm=wheel_diameter_mm, max_order=max_order)
    )


def read_report(path: PathArg) -> Report:
    """A ``report.json`` read and verified as ``axlelife check`` reads it."""
    return Report(_native.read_report(os.fspath(path)))
