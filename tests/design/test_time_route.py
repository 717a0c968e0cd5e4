"""The time route of sweep, compare and optimize (issue 12 item 3): any road, batched rows."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wheelvib.cli import main
from wheelvib.design.compare import compare_cushions
from wheelvib.design.optimize import OutputContext, TimeRideSpec, evaluate_outputs
from wheelvib.design.sweep import _batchable, evaluate_chunk
from wheelvib.errors import ParameterError
from wheelvib.model.io import model_to_toml
from wheelvib.ride import ride

ROAD = "joints:width=0.03,spacing=0.3"
OUTPUTS = ["seat_a_w", "pelvis_vdv", "head_mtvv", "pelvis_rms_acceleration"]


def test_batched_sweep_rows_equal_single_rides(paper_model):
    """Rows of a time-route sweep over cushion stiffness and damping share one road in one
    batch kernel call; each equals `wheelvib ride` of its own model (issue: 1e-6; the same
    kernel arithmetic, reductions summed in another order)."""
    ctx = OutputContext(ride=TimeRideSpec(ROAD, 1.0, 4.0))
    names = ["k7.stiffness_n_per_m", "k7.damping_n_s_per_m"]
    rows = np.array([[1.5e4, 300.0], [2.55e4, 378.0], [6e4, 900.0]])
    assert _batchable(paper_model, names, ctx)
    got = evaluate_chunk(model_to_toml(paper_model), names, rows, OUTPUTS, ctx)
    for i, row in enumerate(rows):
        m = paper_model.with_parameters(dict(zip(names, row, strict=True)))
        r = ride(m, ROAD, 1.0, 4.0, seed=1, summary_only=True)
        ref = [
            r.bodies["seat"].a_w_m_s2,
            r.bodies["pelvis"].vdv_m_s1_75,
            r.bodies["head"].mtvv_m_s2,
            r.bodies["pelvis"].response["rms_acceleration_m_s2"],
        ]
        np.testing.assert_allclose(got[i], ref, rtol=1e-6)
    # a swept wheel radius changes the road: one ride per row (still the same numbers)
    assert not _batchable(paper_model, ["front_right.wheel_radius_m"], ctx)


def test_compare_on_the_time_route_is_rides_verdict(paper_model):
    ride_spec = TimeRideSpec("threshold:height=0.02,length=0.05", 1.0, None)
    cmp = compare_cushions(paper_model, ["foam", "none"], [1.0, 2.0], ride=ride_spec,
                           bodies=["seat"])  # fmt: skip
    ref = ride(paper_model, "threshold:height=0.02,length=0.05", summary_only=True)
    v = cmp.verdicts[("foam", "seat")]
    assert v.vdv_source == "measured" and v.a_w_m_s2 == pytest.approx(
        ref.bodies["seat"].a_w_m_s2, rel=1e-12
    )


def test_time_only_outputs_refused_on_the_spectral_route(paper_model):
    with pytest.raises(ParameterError, match="time route"):
        evaluate_outputs(paper_model, ["pelvis_vdv"], OutputContext())


def test_cli_time_routes(tmp_path, capsys):
    assert main(["compare", "--road", ROAD, "--route", "time", "--duration", "5",
                 "--bodies", "seat", "--json"]) == 0  # fmt: skip
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert rows[0]["vdv_kind"].startswith("measured")
    out = tmp_path / "sw"
    assert main(["sweep", "--param", "k7.stiffness_n_per_m=1e4:5e4:3", "--output", "seat_a_w",
                 "--road", ROAD, "--route", "time", "--duration", "3", "--out", str(out),
                 "--workers", "1", "--json"]) == 0  # fmt: skip
    assert json.loads(capsys.readouterr().out)["rows"] == 3
    assert (out / "results.csv").read_text().splitlines()[0].endswith("seat_a_w")
    assert main(["compare", "--road", ROAD, "--contact", "unilateral"]) == 2
    assert "--route time" in capsys.readouterr().err


@pytest.mark.parametrize("layout", ["auto", "lanes"])
def test_batched_rows_do_not_depend_on_the_rows_stepped_with_them(paper_model, layout):
    """A sweep's table is the same whether its rows are stepped 256 to a call (in this
    process), 16 to a chunk (workers, Dask) or one by one: the sweep fixes the batch layout
    once (``batch_layout``) and the sparse factor's elimination order comes from the
    model's structure, so a grid from 0 (a link with k = c = 0 in some rows only, or in
    every row of a chunk) gives every row the same bits in any grouping (the review's
    case: chunks 2e-15 apart)."""
    from dataclasses import replace

    from wheelvib.design.sweep import SPARSE_SWEEP_ROWS, batch_layout

    assert batch_layout(SPARSE_SWEEP_ROWS) in ("auto", "lanes")  # lanes without numba
    assert batch_layout(SPARSE_SWEEP_ROWS - 1) == "lanes"
    ctx = replace(OutputContext(ride=TimeRideSpec(ROAD, 1.0, 1.0)), batch_layout=layout)
    names = ["k2.stiffness_n_per_m", "k2.damping_n_s_per_m"]
    rows = np.array([[0.0, 0.0], [0.0, 500.0], [3e4, 0.0], [3e4, 500.0]])
    toml = model_to_toml(paper_model)
    together = evaluate_chunk(toml, names, rows, OUTPUTS, ctx)
    for i in range(rows.shape[0]):
        alone = evaluate_chunk(toml, names, rows[i : i + 1], OUTPUTS, ctx)
        np.testing.assert_array_equal(alone[0], together[i])
    both_zero = evaluate_chunk(toml, names, rows[:1].repeat(2, axis=0), OUTPUTS, ctx)
    np.testing.assert_array_equal(both_zero[0], together[0])


def test_batched_rows_ride_at_their_own_time_step(paper_model):
    """Over a road with edges and no given step, each ride's step follows its model's
    highest natural frequency; rows that change it (a stiffer k8) are stepped at their own
    step, one kernel call per step (found by the review: every row rode the first row's
    step, and a resumed sweep's rows differed from a whole run's by 5e-4)."""
    from wheelvib.analysis.timestep import ride_time_step
    from wheelvib.excitation.road_spec import parse_road
    from wheelvib.model import assemble

    names = ["k8.stiffness_n_per_m"]
    rows = np.array([[183200.0], [3000000.0]])
    ctx = OutputContext(ride=TimeRideSpec(ROAD, 1.0, 1.0))
    toml = model_to_toml(paper_model)
    steps = [
        ride_time_step(None, parse_road(ROAD), 1.0, system=assemble(
            paper_model.with_parameters({names[0]: float(r[0])}))).dt_s
        for r in rows
    ]  # fmt: skip
    assert steps[0] != steps[1]  # the case: two steps in one call
    together = evaluate_chunk(toml, names, rows, OUTPUTS, ctx)
    for i in range(2):
        alone = evaluate_chunk(toml, names, rows[i : i + 1], OUTPUTS, ctx)
        np.testing.assert_array_equal(alone[0], together[i])
        m = paper_model.with_parameters({names[0]: float(rows[i, 0])})
        r = ride(m, ROAD, 1.0, 1.0, seed=1, summary_only=True)
        assert together[i, 0] == pytest.approx(r.bodies["seat"].a_w_m_s2, rel=1e-6)
