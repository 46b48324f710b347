"""Every function of `axlelife` on the shipped examples, compared with the CLI's output files
(byte for byte, the timing masked)."""

from __future__ import annotations

import json
from pathlib import Path

import polars as pl
import pytest

import axlelife
from conftest import REPO, mask_json_timing, mask_timing_line, without_timing

WHEELS = REPO / "profiles" / "wheels" / "measured-example.csv"


def same_folder(a: Path, b: Path, json_name: str) -> None:
    """Two output folders hold the same files with the same bytes (timing masked), subfolders
    (an uncertainty study's samples/) included: there every .json is a report."""
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir())
    for n in names:
        if (a / n).is_dir():
            for m in sorted(p.name for p in (a / n).iterdir()):
                same_folder_file(a / n / m, b / n / m, m.endswith(".json"))
            continue
        same_folder_file(a / n, b / n, n == json_name)


def same_folder_file(a: Path, b: Path, is_json: bool) -> None:
    """One file of two output folders: the same bytes, timing masked."""
    x, y = a.read_bytes(), b.read_bytes()
    n = a.name
    if is_json:
        assert mask_json_timing(x.decode()) == mask_json_timing(y.decode()), n
    elif n.endswith((".md", ".html")):
        assert mask_timing_line(x.decode()) == mask_timing_line(y.decode()), n
    else:
        assert x == y, n


def test_run_writes_the_cli_files(py_report, cli_report):
    report, out = py_report
    same_folder(out, cli_report, "report.json")
    assert (out / "report.json").read_text() == report.json_text()
    assert report.json == json.loads((cli_report / "report.json").read_text()) | {
        "timing": report.json["timing"]
    }


def test_write_gives_the_same_folder(py_report, tmp_path):
    report, out = py_report
    written = report.write(tmp_path / "again")
    same_folder(written, out, "report.json")
    # Byte-identical, timing included: the same report object.
    assert (written / "report.json").read_bytes() == (out / "report.json").read_bytes()


def test_tables_are_the_cli_parquet_files(py_report, cli_report):
    report, _ = py_report
    for name in ("bearings", "rows", "conditions", "exceedance"):
        df = getattr(report, name)
        assert isinstance(df, pl.DataFrame) and df.height > 0, name
        assert df.equals(pl.read_parquet(cli_report / f"{name}.parquet")), name
    assert report.bearings.height == len(report.json["bearings"]) == 8
    h = report.headline
    assert h["route"] == "small" and h["worst_bearing"] == report.json["worst_bearing"]
    assert h["conditions"] == len(report.json["conditions"])


def test_repr_html_shows_headline_and_plots(py_report):
    report, _ = py_report
    page = report._repr_html_()
    assert "Route assessment: small" in page
    assert report.headline["worst_bearing"] in page
    assert "<svg" in page
    assert "small" in repr(report)


SMALL_ROUTE_DICT = {
    "name": "small",
    "vehicle": "crh-paper",
    "bearing": "tbu-130x240x160",
    "track": "crts2-slab",
    "seed": 7,
    "service": {"annual_km": 400000, "design_life_km": 2000000},
    "load_states": [{"name": "full", "payload_kg": 6000, "share": 1}],
    "wheels": {
        "reprofiling_interval_km": 100000,
        "polygon_grid_km": 100000,
        "polygon": [{"order": 20, "km": [0, 100000], "amplitude_mm": [0.005, 0.08]}],
    },
    "simulation": {"window_s": 0.2, "settle_s": 0.15, "output_rate_hz": 4000},
    "segments": [
        {
            "name": "line",
            "length_km": 10,
            "speed_kmh": 250,
            "irregularity": {"spectrum": "cn-hsr-ballastless", "scale": 1},
        }
    ],
    "uncertainty": {
        "inputs": [
            {"path": "wheels.polygon_scale", "distribution": "lognormal", "median": 1.0, "sigma": 0.3}
        ]
    },
}


def test_route_as_yaml_string_and_dict_gives_the_same_report(py_report, small_route, session_dir):
    report, _ = py_report
    cache = session_dir / "py-cache"
    from_text = axlelife.run(small_route.read_text(), cache_dir=cache, progress=False)
    from_dict = axlelife.run(SMALL_ROUTE_DICT, cache_dir=cache, progress=False)
    for r in (from_text, from_dict):
        # The same conditions (ids cover every simulation input), hence all from the cache.
        assert r.headline["from_cache"] == r.headline["conditions"] and r.headline["simulated"] == 0
        assert r.json["bearings"] == report.json["bearings"]
        assert r.bearings.equals(report.bearings)
    # The YAML text is the file's: the same input digest, so the same report up to its origin.
    assert from_text.json["input_digest"] == report.json["input_digest"]


def test_check_matches_cli(py_report, cli_report, cli):
    report, _ = py_report
    for rules in ("multiple-unit-guideline", "strict-example"):
        v = axlelife.check(report, rules)
        c = cli("check", "--rules", rules, cli_report / "report.json", "--format", "json")
        assert v.exit_code == c.returncode, rules
        assert v.json == json.loads(c.stdout), rules
        v_file = axlelife.check(cli_report / "report.json", rules)
        assert v_file.json == v.json
    assert {axlelife.check(report, r).passed for r in ("multiple-unit-guideline", "strict-example")} == {
        True,
        False,
    }, "the examples should include a passing and a failing rule set"


def test_check_raises_rule_failed_only_when_asked(py_report):
    report, _ = py_report
    failing = next(
        r for r in ("strict-example", "multiple-unit-guideline") if not axlelife.check(report, r).passed
    )
    with pytest.raises(axlelife.RuleFailed) as e:
        axlelife.check(report, failing, raise_on_fail=True)
    assert isinstance(e.value.verdict, axlelife.Verdict) and not e.value.verdict.passed
    assert isinstance(e.value, axlelife.Error)


def test_run_with_rules_puts_verdicts_in_the_report(session_dir, small_route, cli):
    r = axlelife.run(
        small_route, rules="multiple-unit-guideline", cache_dir=session_dir / "py-cache", progress=False
    )
    assert r.verdict is not None and r.json["verdicts"] is not None
    out = session_dir / "cli-rules"
    c = cli(
        "run", small_route, "--rules", "multiple-unit-guideline", "--out", out,
        "--cache-dir", session_dir / "cli-cache", "--quiet",
    )
    assert c.returncode == r.verdict.exit_code
    assert mask_json_timing(r.json_text()) == mask_json_timing((out / "report.json").read_text())


def test_diff_matches_cli(py_report, cli_report, cli):
    _, out = py_report
    base, new = out / "report.json", cli_report / "report.json"
    d = axlelife.diff(base, new, max_l10_drop_pct=5)
    c = cli("diff", base, new, "--max-l10-drop-pct", "5", "--format", "json")
    assert d.exit_code == c.returncode == 0
    assert d.json == json.loads(c.stdout)
    assert d.text() == cli("diff", base, new, "--max-l10-drop-pct", "5").stdout
    report, _ = py_report
    assert axlelife.diff(report, report).exit_code == 0


def test_plan_matches_cli(session_dir, small_route, cli, tmp_path):
    p = axlelife.plan(
        small_route,
        rules="reprofiling-planning",
        intervals_km=[50000, 100000],
        cache_dir=session_dir / "py-cache",
        out=tmp_path / "py",
        progress=False,
    )
    c = cli(
        "plan", small_route, "--rules", "reprofiling-planning", "--intervals-km", "50000,100000",
        "--out", tmp_path / "cli", "--cache-dir", session_dir / "cli-cache", "--quiet",
    )
    assert p.exit_code == c.returncode
    same_folder(tmp_path / "py", tmp_path / "cli", "plan.json")
    assert p.intervals.equals(pl.read_parquet(tmp_path / "cli" / "plan.parquet"))
    assert p.intervals.height == 2
    assert "Interval plan" in p._repr_html_()


def test_uncertainty_matches_cli(session_dir, small_route, cli, tmp_path):
    u = axlelife.uncertainty(
        small_route, samples=3, seeds_per_condition=1, cache_dir=session_dir / "py-cache",
        out=tmp_path / "py", progress=False,
    )
    cli(
        "uncertainty", small_route, "--samples", "3", "--seeds-per-condition", "1",
        "--out", tmp_path / "cli", "--cache-dir", session_dir / "cli-cache", "--quiet",
    )
    same_folder(tmp_path / "py", tmp_path / "cli", "uncertainty.json")
    assert u.json["samples"] == 3
    assert u.json["seeds_per_condition"] == 1
    assert "Uncertainty study" in u._repr_html_()
    # check of the study: the same verdicts as the CLI's check of the same file.
    study = tmp_path / "py" / "uncertainty.json"
    v = axlelife.check(study, "multiple-unit-guideline")
    c = cli("check", "--rules", "multiple-unit-guideline", study, "--json")
    assert v.exit_code == c.returncode
    assert v.json["checks"] == json.loads(c.stdout)["checks"]
    assert "samples" in v.json["checks"][0]["metric"]


def test_simulate_matches_cli(cli, tmp_path):
    calls = []
    s = axlelife.simulate(
        "wheelset-smooth", duration_s=0.3, out=tmp_path / "py", progress=lambda *a: calls.append(a)
    )
    cli("simulate", "wheelset-smooth", "--duration-s", "0.3", "--out", tmp_path / "cli", "--quiet")
    timing = ("wall_time_s", "realtime_factor", "static_solve_wall_s")
    for d in (tmp_path / "py", tmp_path / "cli"):
        assert sorted(p.name for p in d.iterdir()) == ["histories.parquet", "summary.json"]
    assert without_timing((tmp_path / "py" / "summary.json").read_text(), *timing) == without_timing(
        (tmp_path / "cli" / "summary.json").read_text(), *timing
    )
    assert (tmp_path / "py" / "histories.parquet").read_bytes() == (
        tmp_path / "cli" / "histories.parquet"
    ).read_bytes()
    h = s.histories
    assert h.columns[0] == "time_s" and h.height > 100
    assert h.equals(pl.read_parquet(tmp_path / "cli" / "histories.parquet"))
    assert s.json["case"] == "wheelset-smooth"
    assert calls and calls[-1][2] == pytest.approx(1.0, abs=0.02)
    assert "<svg" in s._repr_html_()


def test_wheel_matches_cli(cli, tmp_path):
    w = axlelife.wheel(WHEELS)
    c = cli("wheel", WHEELS, "--json", "--plot", tmp_path / "cli.svg")
    assert w.json == json.loads(c.stdout)
    assert w.svg() == (tmp_path / "cli.svg").read_text()
    assert w.text() == cli("wheel", WHEELS).stdout
    w.write(tmp_path / "py")
    assert (tmp_path / "py" / "wheel.json").read_text() == c.stdout
    assert (tmp_path / "py" / "wheel.svg").read_text() == (tmp_path / "cli.svg").read_text()
    assert w.orders.height > 0 and set(w.orders["wheel"]) == {x["wheel"] for x in w.json["wheels"]}
    assert "<svg" in w._repr_html_()


def test_read_report_round_trips(py_report):
    report, out = py_report
    again = axlelife.read_report(out / "report.json")
    assert again.json_text() == report.json_text()
    assert again.bearings.equals(report.bearings)
