"""The example notebooks run, on the committed models, as a user would run them (so they cannot
rot): each executed top to bottom in a fresh kernel, from its own folder."""

from __future__ import annotations

from pathlib import Path

import nbformat
from nbclient import NotebookClient

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _run(name: str) -> list[str]:
    """Execute examples/NAME in a fresh python3 kernel; the printed text of every cell."""
    nb = nbformat.read(EXAMPLES / name, as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(EXAMPLES)}}).execute()  # fmt: skip
    out = []
    for cell in nb.cells:
        for o in cell.get("outputs", []):
            if o.get("output_type") == "stream":
                out.append(o["text"])
    return out


def test_the_controller_how_to_runs_and_its_designs_meet_the_requirements():
    """The how-to's story on the committed converged models: the LQG servo with the default
    campaign's weights misses the 45 deg disk phase margin (44.2 deg), the H-infinity one and
    the LQG one with the longer integral time meet every requirement of docs/control.md."""
    text = "".join(_run("design_a_controller.ipynb"))
    assert "  LQG meets the requirements: False" in text, text
    assert "  H-infinity meets the requirements: True" in text, text
    assert "  LQG, integral_time 2 meets the requirements: True" in text, text
    assert "wrote" in text
