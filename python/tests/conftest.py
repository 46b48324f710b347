"""Shared fixtures: the repository, the CLI binary built in the same target dir, the small
example route, and a helper that runs the CLI."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "python" / "examples"
SMALL_ROUTE = EXAMPLES / "small-route.yaml"


def _binary() -> Path:
    if os.environ.get("AXLELIFE_BIN"):
        return Path(os.environ["AXLELIFE_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for profile in ("debug", "release"):
        p = target / profile / "axlelife"
        if p.exists():
            return p
    pytest.exit("no axlelife binary: build it (cargo build) or set AXLELIFE_BIN", returncode=2)


@pytest.fixture(scope="session")
def cli():
    """cli(*args, cwd=...) -> CompletedProcess of the axlelife binary."""
    exe = _binary()

    def call(*args: str, cwd: Path | None = None, check: bool = True) -> subprocess.CompletedProcess:
        r = subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True)
        if check and r.returncode not in (0, 1):
            raise AssertionError(f"axlelife {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r

    return call


@pytest.fixture(scope="session")
def small_route() -> Path:
    return SMALL_ROUTE


@pytest.fixture(scope="session")
def session_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("axlelife")


@pytest.fixture(scope="session")
def cli_report(cli, session_dir, small_route) -> Path:
    """The CLI's report folder of the small route (its own cache)."""
    out = session_dir / "cli-report"
    cli("run", small_route, "--out", out, "--cache-dir", session_dir / "cli-cache", "--quiet")
    return out


@pytest.fixture(scope="session")
def py_report(session_dir, small_route):
    """The small route's report from Python (its own cache), written to py-report/."""
    import axlelife

    out = session_dir / "py-report"
    r = axlelife.run(small_route, cache_dir=session_dir / "py-cache", out=out, progress=False)
    return r, out


def without_timing(text: str, *keys: str) -> dict:
    """A JSON document without its timing block (and any other named top-level keys)."""
    d = json.loads(text)
    for k in ("timing", *keys):
        d.pop(k, None)
    return d


def mask_json_timing(text: str) -> str:
    """A pretty-printed JSON document's text with its top-level `timing` block replaced."""
    import re

    masked, n = re.subn(r'\n  "timing": \{.*?\n  \}', '\n  "timing": "…"', text, count=1, flags=re.S)
    assert n == 1, "no timing block"
    return masked


def mask_timing_line(text: str) -> str:
    """A Markdown or HTML page without its timing sentence ("Timing (varies between runs): …",
    "_Timing (not part of the byte-identity guarantee): …")."""
    import re

    return re.sub(r"Timing \((?:varies between runs|not part of the byte-identity guarantee)\):[^<\n]*", "Timing: …", text)


def copy_tree(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    return dst
