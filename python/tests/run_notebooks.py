"""Executes every notebook under examples/ with nbclient (CI: `python python/tests/run_notebooks.py`)."""

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[2]


def main() -> int:
    books = sorted((ROOT / "examples").glob("*.ipynb"))
    if not books:
        print("no notebook under examples/")
        return 1
    for path in books:
        nb = nbformat.read(path, as_version=4)
        NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "examples")}}).execute()
        print(f"executed {path.relative_to(ROOT)}: {len(nb.cells)} cells")
    return 0


if __name__ == "__main__":
    sys.exit(main())
