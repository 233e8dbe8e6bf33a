"""The notebook executes with every picture shown; the typed examples and
the docs' code pass `mypy --strict` and run."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def test_the_notebook_executes_and_shows_every_picture() -> None:
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    path = ROOT / "examples" / "lighting.ipynb"
    nb = nbformat.read(path, as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}).execute()
    pictures = 0
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        assert not [o for o in cell.outputs if o.output_type == "error"], cell.source
        if "image" in cell.metadata.get("tags", []):
            kinds = {k for o in cell.outputs for k in o.get("data", {})}
            assert kinds & {"image/png", "image/svg+xml"}, f"no picture from:\n{cell.source}"
            pictures += 1
    assert pictures >= 9


def python_blocks(markdown: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", markdown.read_text(), flags=re.S)


def test_the_docs_examples_run(tmp_path: Path) -> None:
    blocks = python_blocks(ROOT / "docs" / "python.md")
    assert len(blocks) >= 4
    for i, block in enumerate(blocks):
        script = tmp_path / f"block{i}.py"
        script.write_text(block)
        run = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, f"docs/python.md block {i}:\n{block}\n{run.stderr}"


def test_the_examples_and_the_package_pass_mypy_strict(tmp_path: Path) -> None:
    pytest.importorskip("mypy")
    blocks = python_blocks(ROOT / "docs" / "python.md")
    for i, block in enumerate(blocks):
        (tmp_path / f"docs_block{i}.py").write_text(block)
    package = ROOT / "crates" / "luxel-py"
    targets = [str(package / "python" / "luxel"), str(ROOT / "examples" / "distributed_scaling.py"), str(tmp_path)]
    run = subprocess.run([sys.executable, "-m", "mypy", "--config-file", str(package / "mypy.ini"), *targets], capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
