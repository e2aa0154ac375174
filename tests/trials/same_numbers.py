"""Compare a regenerated data file with the bundled one: the same text, every number to 1e-9.

Not bitwise: a change in the engine's summation order or the CPU's instructions moves the
last digits of a truth simulation, not its physics."""

import re
from pathlib import Path

import numpy as np

NUMBER = re.compile(r"-?\d+\.?\d*(?:[eE][-+]?\d+)?")


def assert_same_numbers(new: Path, old: Path, rtol: float = 1e-9) -> None:
    """Equal line counts, equal text with the numbers masked, every number equal to ``rtol``."""
    a_lines, b_lines = Path(new).read_text().splitlines(), Path(old).read_text().splitlines()
    assert len(a_lines) == len(b_lines), f"{old.name}: line count"
    for i, (a, b) in enumerate(zip(a_lines, b_lines)):
        assert NUMBER.sub("#", a) == NUMBER.sub("#", b), f"{old.name} line {i + 1}: {a!r} vs {b!r}"
        x = np.array([float(v) for v in NUMBER.findall(a)])
        y = np.array([float(v) for v in NUMBER.findall(b)])
        np.testing.assert_allclose(x, y, rtol=rtol, atol=rtol, err_msg=f"{old.name} line {i + 1}")
