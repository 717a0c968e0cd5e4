"""Fitting model parameters to a measured transmissibility or apparent mass.

Bounded nonlinear least squares (``scipy.optimize.least_squares``, trust-region reflective)
over chosen parameters such as ``k7.stiffness_n_per_m`` and ``k7.damping_n_s_per_m``,
optionally in log coordinates (theta = ln p, so a positive parameter stays positive and the
steps are relative).

Residuals (N points, weights w_i >= 0, default 1)::

    r_i = sqrt(w_i) * (|H_model(f_i)| - |H_measured(f_i)|)                 (magnitude only)
    r   = sqrt(w)  * [Re(H_model - H_meas), Im(H_model - H_meas)]         (use_phase=True)

Uncertainty (linearised, at the optimum): with J the Jacobian of r with respect to theta,
s^2 = SSR / (n_res - P), cov(theta) = s^2 (J^T J)^-1, standard errors sqrt(diag(cov)) and
95 % intervals theta +/- t_{0.975, n_res - P} * se (mapped through exp() for log parameters,
so they are asymmetric in p). Correlation = cov / sqrt(diag diag^T). A parameter is flagged
not identifiable when J is rank-deficient (singular value below 1e-10 of the largest) or when
|corr| > 0.95 with another parameter.

Responses compared (``quantity``):

* ``"transmissibility"``: the body's displacement amplitude (= acceleration amplitude) over a
  reference, as :meth:`wheelvib.analysis.harmonic.HarmonicResponse.transmissibility` (
  ``"paper"`` = seed paper eqs. 71-72, ``"input:NAME"``, ``"body:NAME"``), with the model's own
  wheel amplitudes and phases.
* ``"apparent_mass"`` [kg]: all inputs driven by one rigid platform with the same motion Y0;
  M(f) = F(f) / A0(f), where F is the sum of the forces transmitted through all links that
  touch an input, F = sum_l (k_l + j w c_l)(Y0 - Y_b(l)), and A0 = -w^2 Y0 the platform
  acceleration. (For one mass on one link, M = m * Y / Y0.)

Goodness of fit: seed paper eq. (73) (:func:`wheelvib.fitting.goodness.goodness_of_fit`),
RMSE and R^2 on the magnitudes.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.special
from scipy import optimize

from wheelvib._results import ResultMixin
from wheelvib.analysis.harmonic import input_phasors, receptance
from wheelvib.errors import ModelError, ParameterError
from wheelvib.fitting.goodness import MeasuredCurve, goodness_of_fit, r_squared, rmse
from wheelvib.model.assembly import assemble
from wheelvib.model.topology import Model

CORRELATION_LIMIT = 0.95
RANK_TOLERANCE = 1e-10


@dataclass(frozen=True)
class ParameterSpec:
    """A model parameter with bounds.

    Attributes
    ----------
    name : str
        Model parameter name, ``"<record>.<field>"`` (see ``Model.parameter_names()``), or
        several joined by ``+`` (``"k10.stiffness_n_per_m+k11.stiffness_n_per_m"``): tied
        parameters that take one value (both casters).
    lower, upper : float
        Bounds (SI units of the parameter); lower < upper.
    log : bool
        Work in ln(p) (requires lower > 0).
    """

    name: str
    lower: float
    upper: float
    log: bool = True

    @property
    def targets(self) -> tuple[str, ...]:
        """The model parameters this spec sets (one, or several tied with ``+``)."""
        return tuple(t.strip() for t in self.name.split("+"))

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "lower": self.lower, "upper": self.upper, "log": self.log}

    def to_internal(self, p):
        return np.log(p) if self.log else np.asarray(p, float)

    def from_internal(self, t):
        return np.exp(t) if self.log else np.asarray(t, float)


def parse_parameter_spec(text: str, log: bool | None = None) -> ParameterSpec:
    """Parse ``"name=LOWER:UPPER"`` (e.g. ``"k7.stiffness_n_per_m=1e3:1e6"``).

    Log coordinates are used when ``log`` is None and LOWER > 0.

    Parameters
    ----------
    text : str
        ``"name=LOWER:UPPER"``.
    log : bool, optional
        Work in ln(p) (default: when LOWER > 0).
    """
    if "=" not in text:
        raise ParameterError(f"parameter {text!r} must look like NAME=LOWER:UPPER")
    name, rng = text.split("=", 1)
    parts = rng.split(":")
    if len(parts) != 2:
        raise ParameterError(f"parameter {text!r}: range must be LOWER:UPPER, got {rng!r}")
    try:
        lo, hi = float(parts[0]), float(parts[1])
    except ValueError:
        raise ParameterError(f"parameter {text!r}: bounds must be numbers, got {rng!r}") from None
    return make_spec(name.strip(), lo, hi, log)


def make_spec(name: str, lower: float, upper: float, log: bool | None = None) -> ParameterSpec:
    """Validated :class:`ParameterSpec` (bounds finite, lower < upper, lower > 0 if log).

    Parameters
    ----------
    name : str
        Model parameter ``"<record>.<field>"``, or several joined by ``+`` (tied).
    lower : float
        Lower bound (SI units of the parameter).
    upper : float
        Upper bound, > lower.
    log : bool, optional
        Work in ln(p) (default: when lower > 0).
    """
    if not (math.isfinite(lower) and math.isfinite(upper)):
        raise ParameterError(f"parameter {name!r}: bounds must be finite, got {lower:g}:{upper:g}")
    if lower >= upper:
        raise ParameterError(
            f"parameter {name!r}: lower bound {lower:g} must be < upper bound {upper:g}"
        )
    use_log = (lower > 0) if log is None else bool(log)
    if use_log and lower <= 0:
        raise ParameterError(f"parameter {name!r}: log scale needs lower > 0, got {lower:g}")
    return ParameterSpec(name, float(lower), float(upper), use_log)


#: Domain of each numeric field (strict: must be > 0; else >= 0); other fields are free.
_POSITIVE_FIELDS = ("mass_kg", "wheel_radius_m", "wheelbase_m", "track_width_m")
_NON_NEGATIVE_FIELDS = ("stiffness_n_per_m", "damping_n_s_per_m", "amplitude_m")


def check_parameters(model: Model, specs: Sequence[ParameterSpec]) -> None:
    """Raise :class:`ParameterError` for unknown or repeated names and out-of-domain bounds.

    Domains: masses, wheel radii and geometry > 0; stiffness, damping and amplitudes >= 0;
    a log-parameterised spec needs lower > 0 (checked by :func:`make_spec`, re-checked here
    for specs built directly); the models at all-lower and all-upper bounds must be valid
    (e.g. not leave a body without a stiff path to ground). The message names the parameter
    and the offending bound.
    """
    seen = set()
    known = model.parameter_names()
    for s in specs:
        for target in s.targets:
            if target in seen:
                raise ParameterError(f"parameter {target!r} given twice")
            seen.add(target)
            if target not in known:
                try:
                    model.get_parameter(target)
                except ModelError as exc:
                    raise ParameterError(
                        f"unknown parameter {target!r} ({exc.detail}); e.g. "
                        f"{', '.join(known[:3])}, ..."
                    ) from None
        check_bounds(s)
    for corner in ("lower", "upper"):  # e.g. k = 0 may leave a body without a stiff path
        values = expand_values({s.name: getattr(s, corner) for s in specs})
        try:
            model.with_parameters(values)
        except ModelError as exc:
            text = ", ".join(f"{k}={v:g}" for k, v in values.items())
            raise ParameterError(
                f"the {corner} bounds ({text}) give an invalid model: {exc.detail}"
            ) from None


def expand_values(values: Mapping[str, float]) -> dict[str, float]:
    """``{"a+b": v}`` -> ``{"a": v, "b": v}``: tied parameters take one value."""
    out: dict[str, float] = {}
    for name, v in values.items():
        for target in name.split("+"):
            out[target.strip()] = float(v)
    return out


def check_bounds(spec: ParameterSpec) -> None:
    """Raise :class:`ParameterError` if ``spec``'s bounds leave the parameter's domain."""
    fields = {t.rsplit(".", 1)[-1] for t in spec.targets}
    if len(fields) > 1:
        raise ParameterError(
            f"parameter {spec.name!r}: tied parameters must be of the same kind, got fields "
            f"{', '.join(sorted(fields))}"
        )
    fld = fields.pop()
    if spec.log and spec.lower <= 0:
        raise ParameterError(
            f"parameter {spec.name!r}: lower bound {spec.lower:g} must be > 0 on a log scale"
        )
    if fld in _POSITIVE_FIELDS and spec.lower <= 0:
        raise ParameterError(
            f"parameter {spec.name!r}: lower bound {spec.lower:g} must be > 0 (a {fld})"
        )
    if fld in _NON_NEGATIVE_FIELDS and spec.lower < 0:
        raise ParameterError(
            f"parameter {spec.name!r}: lower bound {spec.lower:g} must be >= 0 (a {fld})"
        )


def model_with_provenance(
    model: Model,
    values: Mapping[str, float],
    how: str,
    name: str,
    description: str,
    details: Mapping[str, str] | None = None,
) -> Model:
    """``model.with_parameters(values)`` with the changed records' ``source`` replaced.

    Each changed body, link or input gets ``source = "<how>: <field> = <value><detail>; ..."``
    (e.g. ``"fitted to m.csv by wheelvib fit: stiffness_n_per_m = 30715 (95 % CI ...)"``),
    so the paper's citation no longer sits next to a value it did not give. Unchanged records
    keep theirs.

    Parameters
    ----------
    values : mapping
        New parameter values (``"k7.stiffness_n_per_m"`` -> value).
    how : str
        Where the new values come from.
    name, description : str
        The new model's name and description.
    details : mapping of str to str, optional
        Per parameter name, text appended after its value (e.g. a confidence interval).
    """
    new = model.with_parameters(expand_values(values), name=name)
    per_record: dict[str, list[str]] = {}
    for pname, v in values.items():
        extra = (details or {}).get(pname, "")
        tied = " (tied: " + pname + ")" if "+" in pname else ""
        for target in pname.split("+"):
            record, fld = target.strip().split(".", 1)
            per_record.setdefault(record, []).append(f"{fld} = {float(v):.6g}{extra}{tied}")

    def fix(records):
        return tuple(
            replace(r, source=f"{how}: " + "; ".join(per_record[r.name]))
            if r.name in per_record
            else r
            for r in records
        )

    # the tables of the model file that are not records get the same provenance; every
    # other part (geometry, contact law, calibration statement) carries over unchanged
    tables = {}
    for table in ("cushion", "unevenness"):
        rec = getattr(new, table)
        if rec is not None and table in per_record:
            tables[table] = replace(rec, source=f"{how}: " + "; ".join(per_record[table]))
    return replace(
        new,
        name=name,
        bodies=fix(new.bodies),
        links=fix(new.links),
        inputs=fix(new.inputs),
        description=description,
        **tables,
    )


# --------------------------------------------------------------------------- responses
def complex_transmissibility(model: Model, frequency_hz, body: str, reference: str = "paper"):
    """Complex ratio Y_body / Y_ref over ``frequency_hz`` (see module docstring).

    Parameters
    ----------
    model : Model
        The model.
    frequency_hz : array_like
        Frequencies [Hz].
    body : str
        The body whose displacement is the numerator.
    reference : str
        The reference of the ratio: "paper" (the tyres' stiffness- and damping-weighted input
        y0_eff, seed paper eqs. 71-72), "input:NAME" or "body:NAME".
    """
    s = assemble(model)
    k = model.body_index(body)
    H = receptance(s, frequency_hz)
    Y0 = input_phasors(model.input_amplitudes_m, model.input_phases_deg)
    Y = H @ Y0
    w = 2 * np.pi * np.asarray(frequency_hz, float)
    if reference == "paper":
        kc = (
            s.input_stiffness.sum(axis=0)[None, :]
            + 1j * w[:, None] * s.input_damping.sum(axis=0)[None, :]
        )
        ref = (kc * Y0[None, :]).sum(axis=1) / kc.sum(axis=1)
    elif reference.startswith("input:"):
        ref = np.full(w.shape, Y0[model.input_index(reference[6:])])
    elif reference.startswith("body:"):
        ref = Y[:, model.body_index(reference[5:])]
    else:
        raise ParameterError(
            f"unknown reference {reference!r}; use 'paper', 'input:NAME' or 'body:NAME'"
        )
    return Y[:, k] / ref


def apparent_mass(model: Model, frequency_hz) -> np.ndarray:
    """Complex apparent mass [kg] of the model on one rigid platform (module docstring).

    Parameters
    ----------
    model : Model
        The model (its bodies on one rigid platform).
    frequency_hz : array_like
        Frequencies [Hz].
    """
    s = assemble(model)
    f = np.asarray(frequency_hz, float)
    if np.any(f <= 0):
        raise ParameterError("apparent mass needs frequencies > 0 Hz")
    w = 2 * np.pi * f
    H = receptance(s, f)
    Y = H.sum(axis=2)  # all inputs driven by Y0 = 1
    inputs = set(model.input_names)
    force = np.zeros(f.shape, complex)
    for ln in model.links:
        if ln.a in inputs or ln.b in inputs:
            body = ln.b if ln.a in inputs else ln.a
            kc = ln.stiffness_n_per_m + 1j * w * ln.damping_n_s_per_m
            force += kc * (1.0 - Y[:, model.body_index(body)])
    return force / (-(w**2))


def model_response(
    model: Model, frequency_hz, quantity: str, body: str, reference: str
) -> np.ndarray:
    """Complex response compared with the measurement."""
    if quantity == "transmissibility":
        return complex_transmissibility(model, frequency_hz, body, reference)
    if quantity == "apparent_mass":
        return apparent_mass(model, frequency_hz)
    raise ParameterError(
        f"unknown quantity {quantity!r}; use 'transmissibility' or 'apparent_mass'"
    )


# --------------------------------------------------------------------------- fitting
@dataclass(frozen=True)
class LeastSquaresFit:
    """Bounded least squares over :class:`ParameterSpec` s, with linearised uncertainty.

    The one implementation of the fit statistics (module docstring) shared by
    :func:`fit_parameters` (curves) and :func:`wheelvib.fitting.calibration.calibrate`
    (measured rides).

    Attributes
    ----------
    names : tuple of str
    initial, values, standard_error, ci_lower, ci_upper : ndarray
        Start values, fitted values, standard errors and 95 % interval bounds (SI).
    correlation : ndarray, shape (P, P)
    residuals : ndarray
        Residuals at the optimum.
    singular_values : ndarray
        Of the Jacobian in the internal (log) coordinates.
    warnings : tuple of str
        Rank deficiency, strong correlations, bounds reached, no convergence.
    n_function_evaluations : int
    success : bool
    message : str
    """

    names: tuple[str, ...]
    initial: np.ndarray
    values: np.ndarray
    standard_error: np.ndarray
    ci_lower: np.ndarray
    ci_upper: np.ndarray
    correlation: np.ndarray
    residuals: np.ndarray
    singular_values: np.ndarray
    warnings: tuple[str, ...]
    n_function_evaluations: int
    success: bool
    message: str
    #: The optimum in the internal (log) coordinates and the Jacobian of the residuals there
    #: (what a warm start of a related fit reuses: :func:`least_squares_fit`'s ``warm``).
    internal: np.ndarray | None = field(default=None, compare=False, repr=False)
    jacobian: np.ndarray | None = field(default=None, compare=False, repr=False)

    def value_map(self) -> dict[str, float]:
        """``{spec name: fitted value}`` (tied names kept joined)."""
        return {n: float(v) for n, v in zip(self.names, self.values, strict=True)}

    def parameters_dict(self) -> list[dict[str, Any]]:
        return [
            {
                "name": n,
                "initial": float(self.initial[i]),
                "value": float(self.values[i]),
                "standard_error": float(self.standard_error[i]),
                "ci95_lower": float(self.ci_lower[i]),
                "ci95_upper": float(self.ci_upper[i]),
            }
            for i, n in enumerate(self.names)
        ]


def least_squares_fit(
    residuals,
    parameters: Sequence[ParameterSpec],
    start: Sequence[float],
    *,
    max_nfev: int = 2000,
    tolerance: float = 1e-12,
    diff_step: float | None = None,
    warm: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> LeastSquaresFit:
    """Minimise ``sum(residuals(values)**2)`` over ``parameters`` within their bounds.

    Parameters
    ----------
    residuals : callable
        ``residuals(values: dict[str, float]) -> ndarray`` with the spec names as keys.
    parameters : sequence of ParameterSpec
    start : sequence of float
        Start values (clipped into the bounds).
    max_nfev, tolerance : int, float
        ``scipy.optimize.least_squares`` limits (trust-region reflective, ``x_scale="jac"``).
    diff_step : float, optional
        Relative finite-difference step of the Jacobian (default: scipy's; larger for
        residuals computed by simulation, whose round-off is larger).
    warm : (theta, f, J), optional
        A warm start: the internal coordinates to start from (e.g. a related fit's
        :attr:`LeastSquaresFit.internal`, instead of ``start``), with the residuals ``f`` and
        their Jacobian ``J`` there, already known (e.g. the rows of a leave-one-out refit in
        the full fit's). The first evaluation and the first Jacobian are then not computed
        again; every later Jacobian is scipy's own forward difference (``approx_derivative``
        with the same relative step, the residuals at the point and the bounds), so the
        iteration is the one a start at ``theta`` would take.
    """
    names = tuple(p.name for p in parameters)
    p0 = np.array(
        [min(max(float(v), p.lower), p.upper) for p, v in zip(parameters, start, strict=True)]
    )
    lo = np.array([p.to_internal(p.lower) for p in parameters], float)
    hi = np.array([p.to_internal(p.upper) for p in parameters], float)
    t0 = np.clip([p.to_internal(v) for p, v in zip(parameters, p0, strict=True)], lo, hi)
    # keep the start strictly inside the box (least_squares requires it)
    t0 = np.clip(t0, lo + 1e-9 * (hi - lo), hi - 1e-9 * (hi - lo))

    def to_values(t):
        return {p.name: float(p.from_internal(ti)) for p, ti in zip(parameters, t, strict=True)}

    def fun(t):
        return residuals(to_values(t))

    jac: Any = "2-point"
    if warm is not None:
        t0 = np.array(warm[0], float)
        fun, jac = _warm_started(fun, t0, warm[1], warm[2], diff_step, (lo, hi))
    res = optimize.least_squares(
        fun,
        t0,
        jac=jac,
        bounds=(lo, hi),
        method="trf",
        x_scale="jac",
        xtol=tolerance,
        ftol=tolerance,
        gtol=tolerance,
        max_nfev=max_nfev,
        diff_step=diff_step,
    )
    t = res.x
    values = np.array([to_values(t)[n] for n in names])
    msgs: list[str] = []
    J = np.asarray(res.jac, float)
    n_res, P = J.shape
    dof = max(n_res - P, 1)
    s2 = float(np.sum(res.fun**2) / dof)
    sv = np.linalg.svd(J, compute_uv=False)
    rank_deficient = sv.size < P or sv[-1] <= RANK_TOLERANCE * max(sv[0], 1e-300)
    if rank_deficient:
        msgs.append(
            "Jacobian is rank-deficient: the parameters are not identifiable from these data "
            "(some combination does not change the response)"
        )
        cov = np.linalg.pinv(J.T @ J) * s2
    else:
        cov = np.linalg.inv(J.T @ J) * s2
    se_t = np.sqrt(np.clip(np.diag(cov), 0, None))
    # Student's t quantile: scipy.stats.t.ppf's own function (bit for bit), without
    # importing scipy.stats (1 s of the verb's start, issue 24)
    tq = float(scipy.special.stdtrit(dof, 0.975))
    ci_lo = np.array(
        [p.from_internal(ti - tq * e) for p, ti, e in zip(parameters, t, se_t, strict=True)]
    )
    ci_hi = np.array(
        [p.from_internal(ti + tq * e) for p, ti, e in zip(parameters, t, se_t, strict=True)]
    )
    se = np.array([v * e if p.log else e for p, v, e in zip(parameters, values, se_t, strict=True)])
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.sqrt(np.diag(cov))
        corr = cov / np.outer(d, d)
    for i in range(P):
        for j in range(i + 1, P):
            if np.isfinite(corr[i, j]) and abs(corr[i, j]) > CORRELATION_LIMIT:
                msgs.append(
                    f"{names[i]} and {names[j]} are strongly correlated (corr = "
                    f"{corr[i, j]:+.3f}): not separately identifiable from these data"
                )
    for i, p in enumerate(parameters):
        if np.isclose(t[i], lo[i], rtol=0, atol=1e-6 * (hi[i] - lo[i])) or np.isclose(
            t[i], hi[i], rtol=0, atol=1e-6 * (hi[i] - lo[i])
        ):
            msgs.append(f"{p.name} ended at a bound ({values[i]:g}); widen the bounds")
    if not res.success:
        msgs.append(f"least squares did not converge: {res.message}")
    return LeastSquaresFit(
        names=names,
        initial=p0,
        values=values,
        standard_error=se,
        ci_lower=ci_lo,
        ci_upper=ci_hi,
        correlation=corr,
        residuals=np.asarray(res.fun, float),
        singular_values=sv,
        warnings=tuple(msgs),
        n_function_evaluations=int(res.nfev),
        success=bool(res.success),
        message=str(res.message),
        internal=np.array(t, float),
        jacobian=J,
    )


def _warm_started(fun, t0, f0, J0, diff_step, bounds):
    """(fun, jac) of :func:`least_squares_fit`'s warm start: ``fun`` answers the start
    ``t0`` with the known ``f0`` once, ``jac`` the known ``J0`` there; elsewhere ``jac`` is
    the forward difference scipy's ``jac="2-point"`` computes (from the residuals of the
    point, which least squares has always just evaluated when it asks for a Jacobian)."""
    from scipy.optimize._numdiff import approx_derivative  # scipy's own "2-point"

    known = {"f": np.array(f0, float), "J": np.array(J0, float)}
    last: dict[str, np.ndarray] = {}

    def fun_w(t):
        t = np.asarray(t, float)
        if "f" in known and np.array_equal(t, t0):
            f = known.pop("f")
        else:
            f = np.asarray(fun(t), float)
        last["t"], last["f"] = t.copy(), f
        return f

    def jac_w(t, *_):
        t = np.asarray(t, float)
        if "J" in known and np.array_equal(t, t0):
            return known.pop("J")
        known.pop("J", None)
        f = last["f"] if "t" in last and np.array_equal(last["t"], t) else None
        return approx_derivative(fun, t, method="2-point", rel_step=diff_step, f0=f, bounds=bounds)

    return fun_w, jac_w


@dataclass(frozen=True)
class FitResult(ResultMixin):
    """Outcome of :func:`fit_parameters`.

    Attributes
    ----------
    names : tuple of str
    initial, values, standard_error : ndarray
        Start values, fitted values and linearised standard errors (SI).
    ci_lower, ci_upper : ndarray
        95 % confidence interval bounds.
    correlation : ndarray, shape (P, P)
    warnings : tuple of str
        Identifiability warnings, bounds reached, etc.
    goodness_of_fit, rmse, r_squared : float
        Seed paper eq. (73), RMSE and R^2 of the fitted magnitudes.
    frequency_hz, measured, fitted, initial_curve : ndarray
        Magnitudes at the measured frequencies.
    model : Model
        The model with the fitted values.
    quantity : str
        What was fitted: "transmissibility" or "apparent_mass" [kg].
    n_function_evaluations : int
        Model evaluations the least-squares solver made.
    success : bool
        Whether the solver reported convergence.
    message : str
        The solver's message.
    """

    names: tuple[str, ...]
    initial: np.ndarray
    values: np.ndarray
    standard_error: np.ndarray
    ci_lower: np.ndarray
    ci_upper: np.ndarray
    correlation: np.ndarray
    warnings: tuple[str, ...]
    goodness_of_fit: float
    rmse: float
    r_squared: float
    frequency_hz: np.ndarray
    measured: np.ndarray
    fitted: np.ndarray
    initial_curve: np.ndarray
    model: Model = field(repr=False)
    quantity: str = "transmissibility"
    n_function_evaluations: int = 0
    success: bool = True
    message: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "quantity": self.quantity,
            "parameters": [
                {
                    "name": n,
                    "initial": float(self.initial[i]),
                    "value": float(self.values[i]),
                    "standard_error": float(self.standard_error[i]),
                    "ci95_lower": float(self.ci_lower[i]),
                    "ci95_upper": float(self.ci_upper[i]),
                }
                for i, n in enumerate(self.names)
            ],
            "correlation": self.correlation,
            "warnings": list(self.warnings),
            "goodness_of_fit": self.goodness_of_fit,
            "rmse": self.rmse,
            "r_squared": self.r_squared,
            "n_points": int(self.frequency_hz.size),
            "n_function_evaluations": self.n_function_evaluations,
            "success": self.success,
            "message": self.message,
        }

    def _table(self) -> dict[str, np.ndarray]:
        """``frequency_hz``, then ``measured_<q>``, ``initial_<q>`` and ``fitted_<q>`` with
        ``<q>`` the fitted quantity and its unit (``transmissibility``,
        ``apparent_mass_kg``)."""
        q = "apparent_mass_kg" if self.quantity == "apparent_mass" else self.quantity
        return {
            "frequency_hz": self.frequency_hz,
            f"measured_{q}": self.measured,
            f"initial_{q}": self.initial_curve,
            f"fitted_{q}": self.fitted,
        }


def fit_parameters(
    model: Model,
    measured: MeasuredCurve,
    parameters: Sequence[ParameterSpec],
    body: str = "seat",
    reference: str = "paper",
    quantity: str = "transmissibility",
    use_phase: bool = False,
    initial: dict[str, float] | None = None,
) -> FitResult:
    """Fit ``parameters`` of ``model`` to ``measured`` by bounded least squares.

    Parameters
    ----------
    model : Model
    measured : MeasuredCurve
        From :func:`wheelvib.fitting.goodness.read_measured_curve`.
    parameters : list of ParameterSpec
    body, reference : str
        Which transmissibility is compared (``quantity="transmissibility"``).
    quantity : {"transmissibility", "apparent_mass"}
    use_phase : bool
        Fit the complex response (requires a ``phase_deg`` column).
    initial : dict, optional
        Start values (default: the model's values, clipped into the bounds).

    Returns
    -------
    FitResult
    """
    if not parameters:
        raise ParameterError("no parameters to fit: give at least one NAME=LOWER:UPPER")
    check_parameters(model, parameters)
    if quantity == "transmissibility":
        model.body_index(body)  # unknown body -> ModelError naming the bodies
    f = np.asarray(measured.frequency_hz, float)
    mag = np.asarray(measured.magnitude, float)
    if f.size < len(parameters) + 1:
        raise ParameterError(
            f"{f.size} measured points cannot determine {len(parameters)} parameters"
        )
    if use_phase and measured.phase_deg is None:
        raise ParameterError("use_phase needs a 'phase_deg' column in the measured file")
    weight = np.ones_like(f) if measured.weight is None else np.asarray(measured.weight, float)
    sw = np.sqrt(weight)
    target = mag * np.exp(1j * np.deg2rad(measured.phase_deg)) if use_phase else mag
    start = [(initial or {}).get(p.name, model.get_parameter(p.targets[0])) for p in parameters]

    def response(values):
        return model_response(
            model.with_parameters(expand_values(values)), f, quantity, body, reference
        )

    def residuals(values):
        resp = response(values)
        if use_phase:
            d = resp - target
            return np.concatenate([sw * d.real, sw * d.imag])
        return sw * (np.abs(resp) - target)

    p0 = [min(max(float(v), p.lower), p.upper) for p, v in zip(parameters, start, strict=True)]
    initial_curve = np.abs(response({p.name: v for p, v in zip(parameters, p0, strict=True)}))
    lsq = least_squares_fit(residuals, parameters, start)
    names, values = lsq.names, lsq.values
    ci_lo, ci_hi = lsq.ci_lower, lsq.ci_upper
    fitted = np.abs(response(lsq.value_map()))
    msgs = list(lsq.warnings)
    what = measured.source or "a measured curve"
    target_text = quantity if quantity == "apparent_mass" else f"{body} {quantity} ({reference})"
    fitted_model = model_with_provenance(
        model,
        lsq.value_map(),
        f"fitted to {what} by wheelvib fit ({target_text})",
        name=f"{model.name}-fitted",
        description=f"{model.name} with {', '.join(names)} fitted to {what} by wheelvib fit "
        f"({target_text}); other values as in {model.name}",
        details={n: f" (95 % CI {ci_lo[i]:.4g} to {ci_hi[i]:.4g})" for i, n in enumerate(names)},
    )
    try:
        r2 = r_squared(mag, fitted)
    except ParameterError:
        r2 = float("nan")
    for m in msgs:
        warnings.warn(m, stacklevel=2)
    return FitResult(
        names=names,
        initial=lsq.initial,
        values=values,
        standard_error=lsq.standard_error,
        ci_lower=ci_lo,
        ci_upper=ci_hi,
        correlation=lsq.correlation,
        warnings=tuple(msgs),
        goodness_of_fit=goodness_of_fit(mag, fitted) if mag.size >= 3 else float("nan"),
        rmse=rmse(mag, fitted),
        r_squared=r2,
        frequency_hz=f,
        measured=mag,
        fitted=fitted,
        initial_curve=initial_curve,
        model=fitted_model,
        quantity=quantity,
        n_function_evaluations=lsq.n_function_evaluations,
        success=lsq.success,
        message=lsq.message,
    )
