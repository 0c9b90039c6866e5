"""The benchmark suite runs (a cheap section of it) and writes the JSON record it promises."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_quick_benchmark_writes_its_record(tmp_path):
    pytest.importorskip("numba")  # section c times the compiled backend
    out = tmp_path / "results.json"
    done = subprocess.run(
        [sys.executable, "-m", "benchmarks", "--quick", "--only", "c", "--json", str(out), "--markdown"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    record = json.loads(out.read_text())
    for key in ("platform", "cpu", "cores", "python", "numpy", "scipy", "numba", "date"):
        assert key in record["machine"], key
    assert record["quick"] is True and record["sections"] == ["c"]
    c = record["results"]["c"]
    for backend in ("numba", "numpy", "local_connection"):
        assert c[backend]["evaluations"] > 0 and c[backend]["seconds"] > 0, backend
        assert c[backend]["per_second"] == c[backend]["evaluations"] / c[backend]["seconds"]
    assert "| measurement | result |" in record["markdown"]
    assert "connection evaluations per second" in done.stdout
