"""The notebook-style example of docs/python.md runs as written."""

from __future__ import annotations

import os
import re

from conftest import REPO


def test_docs_example_runs(tmp_path, monkeypatch):
    text = (REPO / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has no python block"
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("AXLELIFE_REPO", str(REPO))
    scope: dict = {}
    for b in blocks:
        exec(compile(b, "docs/python.md", "exec"), scope)
    assert os.path.exists(tmp_path / "reports" / "small" / "report.json")
