"""The time step's highest natural frequency (issue 24, analysis/timestep.py
``highest_natural_frequency_hz``): bit for bit the modal analysis' own, for every preset,
and stored per stiffness and mass matrices."""

import pytest

from wheelvib.analysis import timestep
from wheelvib.analysis.modal import undamped_modes
from wheelvib.model import list_presets, read_model
from wheelvib.model.assembly import assemble


@pytest.mark.parametrize("name", list_presets())
def test_equals_undamped_modes(name):
    s = assemble(read_model(name))
    f = timestep.highest_natural_frequency_hz(s)
    assert f == float(undamped_modes(s).natural_frequencies_hz.max())
    assert timestep.highest_natural_frequency_hz(s) == f  # from the store


def test_radius_keeps_the_matrices():
    m = read_model("paper13_herl2014")
    a = assemble(m)
    b = assemble(m.with_parameters({"front_right.wheel_radius_m": 0.05}))
    c = assemble(m.with_parameters({"k10.stiffness_n_per_m": 1.1e5}))
    assert (a.stiffness == b.stiffness).all() and (a.mass == b.mass).all()
    assert timestep.highest_natural_frequency_hz(c) != timestep.highest_natural_frequency_hz(a)
