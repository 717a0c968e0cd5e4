"""Least-squares parameter fitting: recovery from synthetic data, identifiability, CLI."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from wheelvib.cli import main
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.fitting.goodness import MeasuredCurve
from wheelvib.fitting.parameters import (
    apparent_mass,
    complex_transmissibility,
    fit_parameters,
    parse_parameter_spec,
)
from wheelvib.io import write_csv
from wheelvib.model import read_model

F = np.linspace(0.5, 20.0, 80)
TRUE = {"k7.stiffness_n_per_m": 31000.0, "k7.damping_n_s_per_m": 520.0}
SPECS = ["k7.stiffness_n_per_m=1e3:1e6", "k7.damping_n_s_per_m=10:1e4"]


def _specs():
    return [parse_parameter_spec(s) for s in SPECS]


def test_recovers_parameters_without_noise(paper_model):
    T = np.abs(complex_transmissibility(paper_model.with_parameters(TRUE), F, "pelvis"))
    res = fit_parameters(paper_model, MeasuredCurve(F, T), _specs(), body="pelvis")
    # noiseless data: recovered to the solver tolerance (xtol/ftol 1e-12); 1e-6 is generous
    np.testing.assert_allclose(res.values, list(TRUE.values()), rtol=1e-6)
    assert res.goodness_of_fit == pytest.approx(1.0, abs=1e-6)
    assert res.rmse < 1e-8
    assert res.model.get_parameter("k7.damping_n_s_per_m") == pytest.approx(520.0, rel=1e-6)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_recovers_parameters_with_noise_within_ci(paper_model, seed):
    T = np.abs(complex_transmissibility(paper_model.with_parameters(TRUE), F, "pelvis"))
    rng = np.random.default_rng(seed)
    noisy = T + 0.02 * rng.standard_normal(T.size)
    res = fit_parameters(paper_model, MeasuredCurve(F, noisy), _specs(), body="pelvis")
    truth = np.array(list(TRUE.values()))
    # 95 % intervals: each contains the truth with probability ~0.95; seeds fixed, so the
    # test is deterministic, and a wrong covariance (e.g. unscaled by s^2) would fail it.
    assert np.all(res.ci_lower <= truth) and np.all(truth <= res.ci_upper)
    assert np.all(res.ci_upper / res.ci_lower < 1.5)  # and the intervals are informative
    # the residual standard deviation estimates the noise level (0.02)
    assert res.rmse == pytest.approx(0.02, rel=0.25)
    assert abs(res.correlation[0, 1]) < 0.95 and not res.warnings


def test_apparent_mass_sdof_closed_form():
    m = read_model("sdof")
    w = 2 * np.pi * F
    kc = 4000.0 + 1j * w * 40.0
    expected = 10.0 * kc / (4000.0 - w**2 * 10.0 + 1j * w * 40.0)  # M = m Y / Y0
    np.testing.assert_allclose(apparent_mass(m, F), expected, rtol=1e-10)


def test_fit_apparent_mass_with_phase():
    m = read_model("sdof")
    true = m.with_parameters({"suspension.stiffness_n_per_m": 5000.0, "mass.mass_kg": 12.0})
    am = apparent_mass(true, F)
    curve = MeasuredCurve(F, np.abs(am), np.rad2deg(np.angle(am)))
    specs = [
        parse_parameter_spec("suspension.stiffness_n_per_m=1e3:1e5"),
        parse_parameter_spec("mass.mass_kg=1:100"),
    ]
    res = fit_parameters(m, curve, specs, quantity="apparent_mass", use_phase=True)
    np.testing.assert_allclose(res.values, [5000.0, 12.0], rtol=1e-6)


def test_unidentifiable_parameter_is_flagged(paper_model):
    # The wheelbase does not enter the harmonic response: its Jacobian column is zero.
    T = np.abs(complex_transmissibility(paper_model, F, "seat"))
    specs = _specs()[:1] + [parse_parameter_spec("geometry.wheelbase_m=0.2:0.8")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = fit_parameters(paper_model, MeasuredCurve(F, T), specs, body="seat")
    assert any("not identifiable" in w for w in res.warnings)


def test_bad_parameters(paper_model):
    curve = MeasuredCurve(F, np.ones_like(F))
    with pytest.raises(ParameterError, match="unknown parameter 'k77.stiffness_n_per_m'"):
        fit_parameters(paper_model, curve, [parse_parameter_spec("k77.stiffness_n_per_m=1:2")])
    with pytest.raises(ParameterError, match="lower bound 9 must be < upper bound 1"):
        parse_parameter_spec("k7.stiffness_n_per_m=9:1")
    with pytest.raises(ParameterError, match="NAME=LOWER:UPPER"):
        parse_parameter_spec("k7.stiffness_n_per_m")
    with pytest.raises(ParameterError, match="phase_deg"):
        fit_parameters(paper_model, curve, _specs(), use_phase=True)
    # domain of the parameter (linear coordinates are chosen for a lower bound <= 0)
    spec = parse_parameter_spec("k7.stiffness_n_per_m=-1:1e6")
    with pytest.raises(ParameterError) as err:
        fit_parameters(paper_model, curve, [spec])
    assert str(err.value).endswith("'k7.stiffness_n_per_m': lower bound -1 must be >= 0 "
                                   "(a stiffness_n_per_m)")  # fmt: skip
    with pytest.raises(ParameterError, match="lower bound 0 must be > 0"):
        fit_parameters(paper_model, curve, [parse_parameter_spec("seat.mass_kg=0:10")])
    with pytest.raises(ParameterError, match="log scale needs lower > 0, got -1$"):
        parse_parameter_spec("k7.damping_n_s_per_m=-1:10", log=True)


def test_cli_fit_writes_a_usable_model(tmp_path, capsys, paper_model):
    T = np.abs(complex_transmissibility(paper_model.with_parameters(TRUE), F, "seat"))
    csv_path = tmp_path / "measured.csv"
    write_csv(csv_path, {"frequency_hz": F, "transmissibility": T}, provenance="synthetic")
    out = tmp_path / "fit"
    args = [
        "fit",
        str(csv_path),
        "--param",
        SPECS[0],
        "--param",
        SPECS[1],
        "--body",
        "seat",
        "--out",
        str(out),
        "--json",
    ]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["parameters"][0]["value"] == pytest.approx(31000.0, rel=1e-6)
    for name in ("fit.json", "fit.csv", "fit.png", "fitted_model.toml"):
        assert (out / name).stat().st_size > 0
    fitted = read_model(out / "fitted_model.toml")
    assert fitted.get_parameter("k7.stiffness_n_per_m") == pytest.approx(31000.0, rel=1e-6)
    # provenance: the changed record says where its values come from, the others are kept
    assert fitted.link("k7").source.startswith(f"fitted to {csv_path} by wheelvib fit")
    assert "Table 1" not in fitted.link("k7").source
    assert fitted.link("k8").source == paper_model.link("k8").source
    assert fitted.name == "paper13-fitted" and "fitted to" in fitted.description
    assert main(["fit", str(csv_path), "--param", "k7.stiffness_n_per_m=-1:1e6"]) == 2
    err = capsys.readouterr().err
    assert "lower bound -1 must be >= 0" in err and "np.float64" not in err
    # the fitted model is accepted by other commands
    assert main(["compare", "--model", str(out / "fitted_model.toml"), "--df", "1"]) == 0
    capsys.readouterr()


@pytest.mark.parametrize(
    "rows, message",
    [
        ("0.0,1.0\n1.0,1.1\n", "frequency must be > 0"),
        ("2.0,1.0\n1.0,1.1\n", "strictly increasing"),
        ("1.0,nan\n2.0,1.1\n", "non-finite"),
    ],
)
def test_cli_fit_bad_measured_file(tmp_path, capsys, rows, message):
    p = tmp_path / "m.csv"
    p.write_text("frequency_hz,transmissibility\n" + rows)
    out = tmp_path / "out"
    assert main(["fit", str(p), "--param", SPECS[0], "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and str(p) in err and err.count("\n") == 1
    assert not out.exists()
    with pytest.raises(InputDataError):
        from wheelvib.fitting.goodness import read_measured_curve

        read_measured_curve(p)


def test_scale_invariant_parameters_are_flagged():
    """T of a base-excited SDOF depends on k/m and c/m only: scaling m, k, c together leaves it
    unchanged, so J (log coordinates) has the null vector (1, 1, 1)."""
    m = read_model("sdof")
    T = np.abs(complex_transmissibility(m, F, "mass", "input:base"))
    specs = [
        parse_parameter_spec("mass.mass_kg=1:100"),
        parse_parameter_spec("suspension.stiffness_n_per_m=100:1e5"),
        parse_parameter_spec("suspension.damping_n_s_per_m=1:1e3"),
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = fit_parameters(
            m,
            MeasuredCurve(F, T),
            specs,
            body="mass",
            reference="input:base",
            initial={"mass.mass_kg": 20.0},
        )
    assert any("identifiable" in w for w in res.warnings)


@pytest.mark.parametrize("reference", ["paper", "input:rear_left", "body:pelvis"])
def test_complex_transmissibility_matches_core(paper_model, reference):
    from wheelvib.analysis.harmonic import harmonic_response

    T = harmonic_response(paper_model, F).transmissibility(reference)[
        :, paper_model.body_index("head")
    ]
    np.testing.assert_allclose(
        np.abs(complex_transmissibility(paper_model, F, "head", reference)), T, rtol=1e-12
    )


def test_warm_start_reuses_the_known_rows_and_ends_where_a_cold_start_does():
    """A leave-one-out refit warm-started at the full fit's optimum (its internal
    coordinates, and its residuals and Jacobian there, the kept rows) skips the first
    evaluation and the first Jacobian (P + 1 evaluations) and ends where a start at the
    full fit's values ends (the iteration is the same: scipy's 2-point differences)."""
    import numpy as np

    from wheelvib.fitting.parameters import least_squares_fit, make_spec

    x = np.linspace(0.0, 1.0, 7)
    y = 2.0 * np.exp(-1.3 * x) + 0.01 * np.cos(9 * x)
    specs = [make_spec("a", 0.1, 10.0), make_spec("b", 0.1, 10.0)]

    def residuals_on(keep, calls):
        def r(v):
            calls.append(1)
            return (v["a"] * np.exp(-v["b"] * x) - y)[keep]

        return r

    every = np.arange(x.size)
    full = least_squares_fit(residuals_on(every, []), specs, [1.0, 1.0], tolerance=1e-10,
                             diff_step=1e-6)  # fmt: skip
    keep = every[every != 3]
    cold_calls, warm_calls = [], []
    start = list(full.values)
    cold = least_squares_fit(residuals_on(keep, cold_calls), specs, start, tolerance=1e-10,
                             diff_step=1e-6)  # fmt: skip
    known = (full.internal, full.residuals[keep], full.jacobian[keep])
    warm = least_squares_fit(residuals_on(keep, warm_calls), specs, start, tolerance=1e-10,
                             diff_step=1e-6, warm=known)  # fmt: skip
    # to the optimiser's tolerance (the refit moved from the full fit's optimum by far more)
    np.testing.assert_allclose(warm.values, cold.values, rtol=1e-7)
    assert np.max(np.abs(cold.values / full.values - 1.0)) > 1e-4
    assert len(warm_calls) == len(cold_calls) - (len(specs) + 1)
    np.testing.assert_allclose(full.jacobian.shape, (x.size, len(specs)))
