"""Bad input raises axlelife.InputError with the CLI's located message; never a crash."""

from __future__ import annotations

import pytest

import axlelife
from conftest import REPO

BAD_SPEED = """name: bad
vehicle: crh-paper
bearing: tbu-130x240x160
track: crts2-slab
seed: 7
service: {annual_km: 400000, design_life_km: 2000000}
load_states:
  - {name: full, payload_kg: 6000, share: 1}
wheels: {reprofiling_interval_km: 100000, polygon_grid_km: 100000}
simulation: {window_s: 0.2, settle_s: 0.15, output_rate_hz: 4000}
segments:
  - name: line
    length_km: 10
    speed_kmh: -250
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1}
"""


def test_bad_route_file_is_located_as_the_cli_says(tmp_path, cli):
    p = tmp_path / "bad.yaml"
    p.write_text(BAD_SPEED)
    with pytest.raises(axlelife.InputError) as e:
        axlelife.run(p, cache_dir=tmp_path / "c", progress=False)
    err = e.value
    assert err.file == str(p)
    assert (err.line, err.column) == (14, 16)
    assert err.field == "segments[0].speed_kmh"
    assert err.value == "-250"
    c = cli("run", p, "--cache-dir", tmp_path / "c", "--quiet", check=False)
    assert c.returncode == 2
    assert str(err) in c.stderr
    assert not (tmp_path / "c").exists() or not any((tmp_path / "c").iterdir())


def test_bad_yaml_text_names_string_and_line(tmp_path):
    with pytest.raises(axlelife.InputError) as e:
        axlelife.run(BAD_SPEED, cache_dir=tmp_path / "c", progress=False)
    assert (e.value.file, e.value.line, e.value.field) == ("<string>", 14, "segments[0].speed_kmh")
    assert isinstance(e.value, ValueError) and isinstance(e.value, axlelife.Error)


def test_bad_dict_names_the_field(tmp_path):
    from test_api import SMALL_ROUTE_DICT

    bad = {**SMALL_ROUTE_DICT, "seed": "seven"}
    with pytest.raises(axlelife.InputError) as e:
        axlelife.run(bad, cache_dir=tmp_path / "c", progress=False)
    assert e.value.file == "<dict>"
    assert e.value.line is not None and e.value.errors


def test_yaml_syntax_error_has_line_and_column(tmp_path):
    with pytest.raises(axlelife.InputError) as e:
        axlelife.simulate("name: x\nmodel: [unclosed\n", progress=False)
    assert e.value.file == "<string>" and e.value.line is not None and e.value.column is not None


def test_unknown_names_and_bad_options(tmp_path, small_route):
    with pytest.raises(axlelife.InputError, match="no built-in route"):
        axlelife.run("no-such-route", progress=False)
    with pytest.raises(axlelife.InputError) as e:
        axlelife.run(small_route, threads=0, cache_dir=tmp_path / "c", progress=False)
    assert e.value.field == "--threads" and e.value.value == "0"
    with pytest.raises(axlelife.InputError, match="no built-in rules"):
        axlelife.plan(small_route, rules="nope", progress=False)
    with pytest.raises(axlelife.InputError) as e:
        axlelife.diff(REPO / "no" / "report.json", REPO / "no" / "report.json", max_l10_drop_pct=200)
    assert e.value.field == "--max-l10-drop-pct"
    with pytest.raises(axlelife.InputError) as e:
        axlelife.uncertainty(small_route, samples=0, progress=False)
    assert e.value.field == "--samples"
    with pytest.raises(axlelife.InputError):
        axlelife.wheel(REPO / "profiles" / "wheels" / "measured-example.csv", max_order=0)
    with pytest.raises(axlelife.InputError) as e:
        axlelife.simulate("wheelset-smooth", duration_s=-1, progress=False)
    assert e.value.field == "--duration-s"


def test_missing_report_is_an_error_not_a_crash(tmp_path):
    with pytest.raises(axlelife.Error):
        axlelife.check(tmp_path / "missing.json", "multiple-unit-guideline")
    bad = tmp_path / "report.json"
    bad.write_text("{not json")
    with pytest.raises(axlelife.InputError) as e:
        axlelife.read_report(bad)
    assert e.value.file == str(bad)


def test_wrong_argument_types_are_type_errors():
    with pytest.raises(TypeError):
        axlelife.run(42)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        axlelife.run("reference-hsr", progress="yes")  # type: ignore[arg-type]
