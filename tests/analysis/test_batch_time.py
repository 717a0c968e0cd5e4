"""Many configurations in one kernel call (issue 12, item 3: analysis/batch_time.py).

References: the single-configuration fused kernel (fused_summary), the in-memory route
(reference Newmark ``simulate`` + ``comfort.verdict.evaluate``) and a summary-only ``ride``.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from wheelvib.analysis import batch, batch_time, fused, streaming
from wheelvib.analysis import step as step_mod
from wheelvib.analysis.transient import simulate
from wheelvib.comfort import verdict
from wheelvib.errors import InputDataError, ParameterError, TimeStepError
from wheelvib.excitation.events import joints
from wheelvib.excitation.wheels import delay_time_step, event_inputs
from wheelvib.model import assemble, read_model
from wheelvib.ride import iter_road_inputs, ride

ROAD = "joints:width=0.02,spacing=0.3"
ISO = ("a_w_m_s2", "vdv_m_s1_75", "mtvv_m_s2", "crest_factor", "peak_m_s2")


def _draws(paper_model, B: int, seed: int) -> dict:
    """B random configurations varying four links and two masses (rank-6 changes)."""
    rng = np.random.default_rng(seed)
    return {
        "k7.stiffness_n_per_m": rng.uniform(1.5e4, 8e4, B),
        "k7.damping_n_s_per_m": rng.uniform(100.0, 1500.0, B),
        "k1.stiffness_n_per_m": paper_model.get_parameter("k1.stiffness_n_per_m")
        * rng.uniform(0.5, 2.0, B),
        "k11.damping_n_s_per_m": paper_model.get_parameter("k11.damping_n_s_per_m")
        * rng.uniform(0.5, 2.0, B),
        "head.mass_kg": rng.uniform(4.0, 7.0, B),
        "pelvis.mass_kg": rng.uniform(20.0, 35.0, B),
    }


@pytest.fixture(scope="module")
def varied(paper_model):
    """Ten configurations varying four links and two masses (rank-6 changes)."""
    values = _draws(paper_model, 10, 3)
    return batch.stack_systems(paper_model, values), values


def _static(system, y0):
    return np.linalg.solve(system.stiffness, system.input_stiffness @ y0)


def test_rows_equal_single_fused_runs(paper_model, varied):
    stack, _ = varied
    chunks = list(iter_road_inputs(paper_model, ROAD, 1.0, 6.0, 1e-3, chunk_samples=1500))
    res = batch_time.batch_ride_metrics(stack, chunks, x0="static", start_s=0.5)
    assert res.n_config == 10 and res.n_samples == 6001
    for i in range(stack.n_config):
        s = stack.system(i)
        single = fused.fused_summary(
            s, chunks, x0=_static(s, chunks[0].displacement_m[0]), start_s=0.5
        )
        ref = single.bodies()
        row = res.row(i)
        for body, vals in row.items():
            for key, value in vals.items():
                # the same compiled per-configuration loop; only the batched construction
                # of the step maps (np.linalg.inv of the stack) may round differently
                assert value == pytest.approx(ref[body][key], rel=1e-12), (i, body, key)


def test_rows_equal_reference_simulate_and_evaluate(paper_model, varied):
    # the textbook route: event inputs in memory, newmark_integrate, sosfilt on the whole
    # record, numpy metrics (cumsum running r.m.s.) -- the tolerance 1e-6
    stack, _ = varied
    ev = joints(0.02, 0.3, 0.01)
    inputs = event_inputs(paper_model, [ev], 1.0, 5.0, 1e-3)
    res = batch_time.batch_ride_metrics(stack, streaming.split_inputs(inputs, 2048), x0="static")
    worst = 0.0
    for i in (0, 4, 9):
        s = stack.system(i)
        hist = simulate(s, inputs, "average", x0=_static(s, inputs.displacement_m[0]))
        summary = hist.summary(0.0)
        for k, body in enumerate(s.body_names):
            e = verdict.evaluate(hist.acceleration_m_s2[:, k], 1000.0, "Wk")
            for key in ISO:
                got = getattr(res, key)[i, k]
                assert got == pytest.approx(getattr(e, key), rel=1e-6), (i, body, key)
                worst = max(worst, abs(got / getattr(e, key) - 1))
            for key, value in summary[body].items():
                assert getattr(res, key)[i, k] == pytest.approx(value, rel=1e-6)
    assert worst < 1e-8  # observed ~1e-11: the 1e-6 target has a wide margin


def test_row_equals_summary_only_ride(paper_model):
    # a sweep row equals a single `ride` with the same parameters (issue 12, item 3)
    k7 = [2.0e4, 3.1e4, 6.0e4]
    models = [paper_model.with_parameters({"k7.stiffness_n_per_m": k}) for k in k7]
    dt = delay_time_step(paper_model, 0.8, 1e-3)
    chunks = iter_road_inputs(paper_model, ROAD, 0.8, 8.0, dt)
    res = batch_time.batch_ride_metrics(models, chunks, x0="static")
    for i, m in enumerate(models):
        r = ride(m, ROAD, 0.8, 8.0, summary_only=True, dt_s=dt)  # the step of the chunks
        for body, v in r.bodies.items():
            vals = v.to_dict()
            k = res.body_names.index(body)
            for key in ("a_w_m_s2", "vdv_m_s1_75", "mtvv_m_s2", "crest_factor"):
                assert getattr(res, key)[i, k] == pytest.approx(vals[key], rel=1e-6)
            for key in ("peak_displacement_m", "rms_acceleration_m_s2"):
                assert getattr(res, key)[i, k] == pytest.approx(vals[key], rel=1e-6)


@pytest.mark.parametrize("method", ["hht", "linear"])
def test_list_of_systems_other_schemes_and_initial_states(paper_model, method):
    systems = [
        assemble(paper_model.with_parameters({"k7.stiffness_n_per_m": k, "seat.mass_kg": m}))
        for k, m in ((2e4, 3.0), (4e4, 5.0), (9e4, 8.0))
    ]
    n = systems[0].n_bodies
    rng = np.random.default_rng(0)
    x0 = rng.normal(0.0, 1e-3, (3, n))
    v0 = rng.normal(0.0, 1e-2, n)  # one vector for all configurations
    chunks = list(streaming.sine_chunks(paper_model, 3.0, 3.0, 1e-3, chunk_samples=999))
    res = batch_time.batch_ride_metrics(systems, chunks, method, x0=x0, v0=v0)
    for i, s in enumerate(systems):
        ref = fused.fused_summary(s, chunks, method, x0=x0[i], v0=v0).bodies()
        for body, vals in res.row(i).items():
            for key, value in vals.items():
                assert value == pytest.approx(ref[body][key], rel=1e-12)


def test_result_to_dict_and_metric(paper_model, varied):
    stack, values = varied
    chunks = iter_road_inputs(paper_model, ROAD, 1.0, 2.0, 1e-3)
    res = batch_time.batch_ride_metrics(stack, chunks, x0="static")
    d = json.loads(json.dumps(res.to_dict()))
    assert d["n_config"] == 10 and len(d["bodies"]["pelvis"]["a_w_m_s2"]) == 10
    assert res.metric("vdv_m_s1_75").shape == (10, 13)
    with pytest.raises(ParameterError, match="unknown metric"):
        res.metric("vdv")
    with pytest.raises(ParameterError, match="out of range"):
        res.row(10)
    # a softer cushion moves the pelvis more (k7 couples pelvis and seat): a sanity check
    # that rows follow their own parameters, not each other's
    pelvis = res.body_names.index("pelvis")
    assert len(set(np.round(res.a_w_m_s2[:, pelvis], 12))) == 10
    no_w = batch_time.batch_ride_metrics(
        stack, iter_road_inputs(paper_model, ROAD, 1.0, 0.5, 1e-3), weighting=None
    )
    assert "a_w_m_s2" not in no_w.row(0)["head"] and np.all(np.isnan(no_w.a_w_m_s2))


def test_bad_inputs(paper_model, paper_system):
    chunks = list(streaming.sine_chunks(paper_model, 3.0, 2.0, 1e-3))
    with pytest.raises(ParameterError, match="empty"):
        batch_time.batch_ride_metrics([], chunks)
    sdof = assemble(read_model("sdof"))
    with pytest.raises(ParameterError, match="shares one topology"):
        batch_time.batch_ride_metrics([paper_system, sdof], chunks)
    with pytest.raises(ParameterError, match="x0 must have shape"):
        batch_time.batch_ride_metrics([paper_system] * 2, chunks, x0=np.zeros((3, 13)))
    with pytest.raises(ParameterError, match="x0 must be None"):
        batch_time.batch_ride_metrics([paper_system], chunks, x0="rest")
    with pytest.raises(InputDataError, match="no input chunks"):
        batch_time.batch_ride_metrics([paper_system], [])
    with pytest.raises(InputDataError, match="shorter than the running"):
        batch_time.batch_ride_metrics(
            [paper_system], streaming.sine_chunks(paper_model, 3.0, 0.5, 1e-3)
        )
    with pytest.raises(InputDataError, match="consecutive"):
        batch_time.batch_ride_metrics([paper_system], [chunks[0], chunks[0]])


def test_unstable_configuration_is_named(paper_model):
    # (no weighting: 500 Hz is below the direct Wk filter's rate)
    # linear acceleration: stable at dt = 2 ms for the paper's model (limit 8.9 ms), but a
    # much stiffer head link raises the top mode beyond the limit in configuration 1
    systems = [
        assemble(paper_model),
        assemble(paper_model.with_parameters({"k1.stiffness_n_per_m": 4e8})),
    ]
    chunks = streaming.sine_chunks(paper_model, 3.0, 2.0, 2e-3)
    with pytest.raises(TimeStepError, match="configuration 1"):
        batch_time.batch_ride_metrics(systems, chunks, "linear", weighting=None)
    # without the check the divergence itself is reported, naming the configuration
    with pytest.raises(TimeStepError, match="configuration 1 diverged"):
        batch_time.batch_ride_metrics(
            systems,
            streaming.sine_chunks(paper_model, 3.0, 20.0, 2e-3),
            "linear",
            weighting=None,
            check=False,
        )


# ----------------------------------------------------------------------------- lanes
@pytest.fixture(scope="module")
def lane_road(paper_model):
    """A short ride in three chunks (1.6 s: one MTVV window and more, 1,000-sample flush
    blocks crossed, a chunk boundary inside a block)."""
    return list(iter_road_inputs(paper_model, ROAD, 1.0, 1.6, 1e-3, chunk_samples=700))


@pytest.mark.parametrize("method", ["average", "hht"])
def test_configuration_lanes_equal_body_lanes_bit_for_bit(varied, lane_road, method):
    """The configuration-lane kernel (four configurations per AVX2 register, SLP
    vectorised) gives every configuration exactly the numbers of the single-configuration
    body-lane kernel: the same operations in the same order per lane, so equality is
    exact (rtol 0, not a tolerance), for 10 configurations (not a multiple of the 4 lanes:
    the last block padded), a start time, HHT's extra state and a chunked road. Any
    miscompilation of the vectorised kernel would show here."""
    stack, _ = varied
    kw = dict(method=method, x0="static", start_s=0.3, check=False)
    lanes = batch_time.batch_ride_metrics(stack, lane_road, layout="lanes", **kw)
    bodies = batch_time.batch_ride_metrics(stack, lane_road, layout="bodies", **kw)
    for key in batch_time.METRICS:
        np.testing.assert_array_equal(getattr(lanes, key), getattr(bodies, key), err_msg=key)


def test_weighted_bodies_subset(varied, lane_road):
    """``bodies=`` weights only the named bodies: theirs equal the full run exactly, the
    others' weighted metrics are NaN, the unweighted ones every body's; unknown names are
    refused by name."""
    stack, _ = varied
    full = batch_time.batch_ride_metrics(stack, lane_road, x0="static", check=False)
    part = batch_time.batch_ride_metrics(
        stack, lane_road, x0="static", check=False, bodies=["head", "seat"]
    )
    k_head, k_seat = full.body_names.index("head"), full.body_names.index("seat")
    for key in ISO:
        got, ref = getattr(part, key), getattr(full, key)
        np.testing.assert_array_equal(got[:, [k_head, k_seat]], ref[:, [k_head, k_seat]])
        others = [j for j in range(len(full.body_names)) if j not in (k_head, k_seat)]
        assert np.all(np.isnan(got[:, others])), key
    for key in batch_time.METRICS[5:]:
        np.testing.assert_array_equal(getattr(part, key), getattr(full, key))
    # the bodies layout too, and its arrays are the caller's (writable: they were a
    # read-only broadcast view there once, and bodies= then failed on it)
    # (bit for bit the dense lanes'; the default here is the sparse layout, equal to
    # round-off: test_sparse_layout_equals_dense_lanes)
    kw = dict(x0="static", check=False, bodies=["head", "seat"])
    part_b = batch_time.batch_ride_metrics(stack, lane_road, layout="bodies", **kw)
    part_l = batch_time.batch_ride_metrics(stack, lane_road, layout="lanes", **kw)
    for key in batch_time.METRICS:
        got = getattr(part_b, key)
        assert got.flags.writeable, key
        np.testing.assert_array_equal(got, getattr(part_l, key), err_msg=key)
        np.testing.assert_allclose(got, getattr(part, key), rtol=5e-12, err_msg=key)
    with pytest.raises(ParameterError, match="nose"):
        batch_time.batch_ride_metrics(stack, lane_road, check=False, bodies=["nose"])
    with pytest.raises(ParameterError, match="layout"):
        batch_time.batch_ride_metrics(stack, lane_road, check=False, layout="diagonal")


def test_highest_mode_of_the_time_step_check(varied):
    """The time-step check's highest mode (``_highest_w2``): the symmetric route of a
    diagonal M gives the eigenvalues of the general M^-1 K to rounding, so the same
    configuration; a non-diagonal M takes the general route."""
    stack, _ = varied
    mats, _, _ = batch_time.stacked_matrices(stack)
    M, K = mats["mass"], mats["stiffness"]
    assert np.count_nonzero(M) == np.count_nonzero(np.einsum("bii->bi", M))  # lumped
    general = np.linalg.eigvals(np.linalg.solve(M, K)).real.max(axis=1)
    got = batch_time._highest_w2(M, K)
    np.testing.assert_allclose(got, general, rtol=1e-12)
    assert int(np.argmax(got)) == int(np.argmax(general))
    # a coupled (non-diagonal, still positive definite) mass matrix: the general route
    Mc = M.copy()
    Mc[:, 0, 1] = Mc[:, 1, 0] = 0.1 * np.minimum(Mc[:, 0, 0], Mc[:, 1, 1])
    general_c = np.linalg.eigvals(np.linalg.solve(Mc, K)).real.max(axis=1)
    np.testing.assert_array_equal(batch_time._highest_w2(Mc, K), general_c)


# ----------------------------------------------------------------------------- sparse layout
@pytest.fixture(scope="module")
def wide(paper_model):
    """70 configurations: two blocks of SPARSE_LANES, the second padded (58 copies)."""
    return batch.stack_systems(paper_model, _draws(paper_model, 70, 11))


@pytest.mark.parametrize("method", ["average", "hht", "linear"])
def test_sparse_layout_equals_dense_lanes(wide, lane_road, method):
    """The sparse factor's solve (other sums: the LDL^T factor, not M_eff^-1) gives every
    configuration the dense lanes' numbers to round-off. 5e-12 relative: observed up to
    1.2e-12 in the peaks and crest factors of the wheels (a peak is one sample, whose
    round-off is not averaged), below 5e-13 in the r.m.s. and VDV values (the step's
    round-off over 1,600 steps of a damped system does not grow); a wrong entry, order or
    lane would be off at 1e-3 or worse."""
    kw = dict(method=method, x0="static", start_s=0.3, check=False)
    dense = batch_time.batch_ride_metrics(wide, lane_road, layout="lanes", **kw)
    sparse = batch_time.batch_ride_metrics(wide, lane_road, layout="sparse", **kw)
    assert sparse.layout == "sparse" and dense.layout == "lanes"
    for key in batch_time.METRICS:
        np.testing.assert_allclose(
            getattr(sparse, key), getattr(dense, key), rtol=5e-12, atol=0, err_msg=key
        )


def test_sparse_layout_rows_equal_reference_route(paper_model, wide):
    # against the textbook route (newmark_integrate + sosfilt + numpy metrics), 1e-6 as
    # the dense layout's test; the default layout of 70 configurations is the sparse one
    ev = joints(0.02, 0.3, 0.01)
    inputs = event_inputs(paper_model, [ev], 1.0, 2.0, 1e-3)
    res = batch_time.batch_ride_metrics(wide, streaming.split_inputs(inputs, 2048), x0="static")
    assert res.layout == "sparse" and res.to_dict()["layout"] == "sparse"
    for i in (0, 33, 69):
        s = wide.system(i)
        hist = simulate(s, inputs, "average", x0=_static(s, inputs.displacement_m[0]))
        for k in range(s.n_bodies):
            e = verdict.evaluate(hist.acceleration_m_s2[:, k], 1000.0, "Wk")
            for key in ISO:
                assert getattr(res, key)[i, k] == pytest.approx(getattr(e, key), rel=1e-6)


def test_sparse_layout_weights_only_asked_bodies(wide, lane_road):
    kw = dict(x0="static", check=False, layout="sparse")
    full = batch_time.batch_ride_metrics(wide, lane_road, **kw)
    part = batch_time.batch_ride_metrics(wide, lane_road, bodies=["head", "seat"], **kw)
    k = [full.body_names.index(b) for b in ("head", "seat")]
    for key in batch_time.METRICS:
        got, ref = getattr(part, key), getattr(full, key)
        if key in ISO:
            np.testing.assert_array_equal(got[:, k], ref[:, k])
            assert np.isnan(np.delete(got, k, axis=1)).all()
        else:
            np.testing.assert_array_equal(got, ref)


def test_auto_layout_choice_and_sparse_refusal(paper_model, varied, wide, lane_road):
    stack, _ = varied  # 10 configurations: the default is the dense lanes (< 48)
    kw = dict(x0="static", check=False)
    assert batch_time.batch_ride_metrics(stack, lane_road, **kw).layout == "lanes"
    assert batch_time.batch_ride_metrics(wide, lane_road, **kw).layout == "sparse"  # 70
    res = batch_time.batch_ride_metrics(stack, lane_road, layout="auto", **kw)
    assert res.layout == "sparse"  # one block of 16 lanes
    dense = batch_time.batch_ride_metrics(stack, lane_road, layout="lanes", **kw)
    np.testing.assert_allclose(res.a_w_m_s2, dense.a_w_m_s2, rtol=5e-12)
    # a configuration's numbers do not depend on its neighbours nor on the block width:
    # the first 10 of 30 (blocks of 16) and of 150 (blocks of 64) equal the 10 alone,
    # bit for bit (what makes a sweep's local, grouped and Dask paths equal)
    first = [stack.system(i) for i in range(10)]
    many = first + [wide.system(i) for i in range(wide.n_config)] * 2  # 150: blocks of 64
    for systems in (first + [wide.system(i) for i in range(20)], many):
        got = batch_time.batch_ride_metrics(systems, lane_road, layout="auto", **kw)
        assert got.layout == "sparse"
        for key in batch_time.METRICS:
            np.testing.assert_array_equal(getattr(got, key)[:10], getattr(res, key), key)
    # a non-symmetric damping matrix: no LDL^T factor; "auto" falls back to the dense
    # maps, "sparse" refuses by name
    s = assemble(paper_model)
    C = s.damping.copy()
    C[0, 1] *= 1.5
    bent = [s.__class__(s.mass, C, s.stiffness, s.input_stiffness, s.input_damping,
                        s.body_names, s.input_names)] * 30  # fmt: skip
    auto = batch_time.batch_ride_metrics(bent, lane_road, x0="static", check=False)
    assert auto.layout == "lanes"
    with pytest.raises(ParameterError, match="layout='sparse'.*symmetric positive definite"):
        batch_time.batch_ride_metrics(bent, lane_road, x0="static", check=False, layout="sparse")


@pytest.mark.parametrize("layout", ["sparse", "lanes", "bodies"])
def test_unweighted_bodies_subset(wide, lane_road, layout):
    """``unweighted_bodies=`` gathers the unweighted peaks and r.m.s. of the named bodies
    only: theirs equal the full run's exactly, the others' are NaN; the weighted metrics
    are untouched; unknown names are refused by name."""
    kw = dict(x0="static", check=False, layout=layout)
    full = batch_time.batch_ride_metrics(wide, lane_road, **kw)
    part = batch_time.batch_ride_metrics(wide, lane_road, unweighted_bodies=["pelvis"], **kw)
    none = batch_time.batch_ride_metrics(wide, lane_road, unweighted_bodies=[], **kw)
    k = full.body_names.index("pelvis")
    for key in batch_time.METRICS[5:]:
        got = getattr(part, key)
        np.testing.assert_array_equal(got[:, k], getattr(full, key)[:, k], err_msg=key)
        assert np.isnan(np.delete(got, k, axis=1)).all(), key
        assert np.isnan(getattr(none, key)).all(), key
    for key in ISO:
        np.testing.assert_array_equal(getattr(none, key), getattr(full, key), err_msg=key)
    with pytest.raises(ParameterError, match="unweighted_bodies.*nose|nose.*unweighted_bodies"):
        batch_time.batch_ride_metrics(wide, lane_road, unweighted_bodies=["nose"], **kw)


def test_structure_keeps_the_order_when_a_link_is_zero_in_every_row(paper_model, lane_road):
    """A link with zero stiffness and damping in every configuration of one call (a sweep's
    grid from 0) changes the union pattern of M_eff, hence the elimination order, hence
    the last bits of every number (found by the review: chunks 2e-15 apart). With the
    model's structural pattern (``structure=``) the order is the model's: a configuration
    gives the same bits alone and with others."""
    from wheelvib.model.assembly import structural_pattern

    def cfg(k, c):
        return assemble(
            paper_model.with_parameters({"k2.stiffness_n_per_m": k, "k2.damping_n_s_per_m": c})
        )

    rows = [cfg(0.0, 0.0), cfg(3e4, 500.0)]
    pattern = structural_pattern(paper_model)
    kw = dict(x0="static", check=False, layout="auto", structure=pattern)
    alone = batch_time.batch_ride_metrics(rows[:1], lane_road, **kw)
    both = batch_time.batch_ride_metrics(rows, lane_road, **kw)
    for key in batch_time.METRICS:
        np.testing.assert_array_equal(getattr(both, key)[:1], getattr(alone, key), key)
    # without it the zero link's entries leave the pattern (the order may differ)
    maps = step_mod.sparse_step_maps(
        *(np.stack([getattr(rows[0], a)]) for a in ("mass", "damping", "stiffness",
          "input_stiffness", "input_damping")), 0.25, 0.5, 0.0, 1e-3)  # fmt: skip
    with_pattern = step_mod.sparse_step_maps(
        *(np.stack([getattr(rows[0], a)]) for a in ("mass", "damping", "stiffness",
          "input_stiffness", "input_damping")), 0.25, 0.5, 0.0, 1e-3, pattern=pattern)  # fmt: skip
    full = step_mod.sparse_step_maps(
        *(np.stack([getattr(rows[1], a)]) for a in ("mass", "damping", "stiffness",
          "input_stiffness", "input_damping")), 0.25, 0.5, 0.0, 1e-3)  # fmt: skip
    assert with_pattern.order == full.order
    assert maps.counts[step_mod.SP_STATE] < full.counts[step_mod.SP_STATE]
