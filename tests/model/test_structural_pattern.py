"""model.assembly.structural_pattern: the entries the structure lets be nonzero (the batch's
sparse factor takes its elimination order from it)."""

from __future__ import annotations

import numpy as np
import pytest

from wheelvib.model import assemble, read_model
from wheelvib.model.assembly import structural_pattern

PRESETS = ["paper13", "paper13_iso5982", "sdof", "seated4", "manual_planar"]


@pytest.mark.parametrize("name", PRESETS)
def test_assembled_nonzeros_lie_in_the_pattern(name):
    model = read_model(name)
    s = assemble(model)
    pattern = structural_pattern(model)
    assert pattern.shape == s.stiffness.shape and pattern.dtype == bool
    for mat in (s.mass, s.damping, s.stiffness):
        assert not np.any((mat != 0) & ~pattern), name
    # every link with values: the pattern is exactly the nonzeros of M + C + K
    if all(ln.stiffness_n_per_m > 0 for ln in model.links) and not model.is_planar:
        np.testing.assert_array_equal(pattern, (s.mass + s.damping + s.stiffness) != 0)


def test_a_zeroed_link_keeps_its_entries():
    model = read_model("paper13")
    zero = model.with_parameters({"k2.stiffness_n_per_m": 0.0, "k2.damping_n_s_per_m": 0.0})
    s = assemble(zero)
    ln = zero.link("k2")
    i, j = zero.body_index(ln.a), zero.body_index(ln.b)
    assert s.stiffness[i, j] == 0 and s.damping[i, j] == 0
    assert structural_pattern(zero)[i, j] and structural_pattern(zero)[j, i]
    np.testing.assert_array_equal(structural_pattern(zero), structural_pattern(model))
