"""Assembly of the system matrices M, C, K and the input matrices K0, C0.

The equations of motion are (seed paper eqs. 34-35)

    M y'' + C y' + K y = F(t),     F(t) = K0 y0(t) + C0 y0'(t),

where y (n bodies) are the absolute vertical displacements about static equilibrium and
y0 (m inputs) are the prescribed ground displacements under the wheels. Each link with
stiffness k and damping c between nodes i and j adds

* between two bodies: k to K[i,i] and K[j,j], -k to K[i,j] and K[j,i] (same for c in C);
* between body i and input p: k to K[i,i] and to K0[i,p] (same for c in C and C0).

**Planar chairs** (docs/planar.md). A body with ``pitch_inertia_kg_m2`` has two DOFs: the
vertical displacement z of its centre of mass (at station ``x_m`` along the chair) and its
pitch theta [rad, small], positive when points ahead of the centre of mass rise. A link end
attached to it at station x moves by z + (x - x_m) theta. Every link is then described by
its attachment vectors: its deformation (end a minus end b) is g . y - h . y0, g over the
DOFs and h over the inputs, and adds k g g^T to K, k g h^T to K0 (c likewise to C, C0); M gets
the pitch inertia on the pitch DOF. For a link between two bodies that only bounce, g has +1
and -1, which is the rule above: a 1-D model's matrices are unchanged.

For the seed paper's model this reproduces eq. (36) with the diagonal sums A01-A12 (eqs.
37-48) and B01-B12 (eqs. 49-60). K0 and C0 are n x m (the paper's "13 x 1" and the 14-entry
force vector of eq. 36 are misprints; see the README errata).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wheelvib.errors import ModelError
from wheelvib.model.topology import PITCH_SUFFIX, Model


@dataclass(frozen=True)
class SystemMatrices:
    """Assembled matrices of a model.

    Attributes
    ----------
    mass : ndarray, shape (n, n)
        M [kg], diagonal.
    damping : ndarray, shape (n, n)
        C [N*s/m], symmetric.
    stiffness : ndarray, shape (n, n)
        K [N/m], symmetric, positive definite for a grounded model.
    input_stiffness : ndarray, shape (n, m)
        K0 [N/m]: force on each body per metre of each input displacement.
    input_damping : ndarray, shape (n, m)
        C0 [N*s/m]: force on each body per m/s of each input velocity.
    body_names, input_names : tuple of str
        The DOF names (``<body>``; ``<body>_pitch`` for a pitching body) and input names.
    gravity_mass_kg : ndarray, shape (n,), optional
        The mass weighed by gravity on each DOF (weight = -g * gravity_mass_kg): the body
        mass on bounce DOFs, 0 on pitch DOFs (they rotate about the centre of mass). Default
        (None): the diagonal of M, as for a 1-D model (:attr:`gravity_load_kg`).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    input_stiffness: np.ndarray
    input_damping: np.ndarray
    body_names: tuple[str, ...]
    input_names: tuple[str, ...]
    gravity_mass_kg: np.ndarray | None = None

    @property
    def gravity_load_kg(self) -> np.ndarray:
        """Mass weighed by gravity on each DOF [kg] (0 on pitch DOFs): the static load is
        -g times this vector (:mod:`wheelvib.model.statics`)."""
        if self.gravity_mass_kg is not None:
            return np.asarray(self.gravity_mass_kg, float)
        return np.diag(self.mass).astype(float)

    @property
    def n_bodies(self) -> int:
        return len(self.body_names)

    @property
    def n_inputs(self) -> int:
        return len(self.input_names)

    def force(self, y0: np.ndarray, y0_dot: np.ndarray) -> np.ndarray:
        """Force vector(s) F = K0 y0 + C0 y0' (seed paper eq. 35).

        ``y0`` and ``y0_dot`` have shape (..., m) [m, m/s]; the result has shape (..., n) [N].
        """
        return np.asarray(y0) @ self.input_stiffness.T + np.asarray(y0_dot) @ self.input_damping.T


def link_vectors(model: Model) -> list[tuple[np.ndarray, np.ndarray]]:
    """Attachment vectors (g over the DOFs, h over the inputs) of every link, model order.

    The deformation of link l (end ``a`` moving up relative to end ``b``) is
    g . y - h . y0 (module docstring). For a body that only bounces the entry is +-1; for a
    pitching body at centre of mass x_m, attached at station x, the bounce entry is +-1 and
    the pitch entry +-(x - x_m) (small angles). An input has its entry in h.
    """
    dofs = {name: i for i, name in enumerate(model.body_names)}
    inputs = {name: p for p, name in enumerate(model.input_names)}
    bodies = {b.name: b for b in model.bodies}
    n, m = len(dofs), len(inputs)
    out = []
    for ln in model.links:
        g = np.zeros(n)
        h = np.zeros(m)
        for end, sign in (("a", 1.0), ("b", -1.0)):
            node = getattr(ln, end)
            if node in inputs:
                h[inputs[node]] -= sign
                continue
            g[dofs[node]] += sign
            body = bodies[node]
            if body.pitches:
                x = model.attachment_x_m(ln, end)
                g[dofs[node] + 1] += sign * (x - float(body.x_m))
        out.append((g, h))
    return out


def structural_pattern(model: Model) -> np.ndarray:
    """Entries of M, C and K that the model's structure lets be nonzero, whatever its values.

    The diagonal, and for each link every pair of the DOFs of the bodies it joins (a
    pitching body's bounce and pitch alike: link_vectors). Boolean, (n_dof, n_dof). The
    nonzeros of :func:`assemble`'s matrices lie in it for any stiffness, damping and mass
    (tested); a link whose stiffness and damping are both zero keeps its entries here. The
    batch kernel's sparse factor takes its elimination order from it, so that every batch
    of rows of one model shares the order (:func:`wheelvib.analysis.batch_time.
    batch_ride_metrics` ``structure=``)."""
    names = model.dof_names
    index = {name: i for i, name in enumerate(names)}
    pattern = np.eye(len(names), dtype=bool)

    def dofs(node: str) -> list[int]:
        return [index[d] for d in (node, f"{node}{PITCH_SUFFIX}") if d in index]

    for ln in model.links:
        d = dofs(ln.a) + dofs(ln.b)  # an input has no DOF
        pattern[np.ix_(d, d)] = True
    return pattern


def gravity_mass_kg(model: Model) -> np.ndarray:
    """Mass weighed by gravity on each DOF [kg]: the body's mass on its bounce DOF, 0 on a
    pitch DOF (it turns about the centre of mass, where the weight acts)."""
    out = []
    for b in model.bodies:
        out.append(float(b.mass_kg))
        if b.pitches:
            out.append(0.0)
    return np.array(out)


def mass_diagonal(model: Model) -> np.ndarray:
    """Diagonal of M: kg on bounce DOFs, kg m^2 on pitch DOFs."""
    out = []
    for b in model.bodies:
        out.append(float(b.mass_kg))
        if b.pitches:
            out.append(float(b.pitch_inertia_kg_m2))
    return np.array(out)


def assemble(model: Model) -> SystemMatrices:
    """Assemble M, C, K, K0 and C0 of ``model`` (seed paper eqs. 34-60).

    Parameters
    ----------
    model : Model

    Returns
    -------
    SystemMatrices

    Raises
    ------
    ModelError
        If K is not positive definite (cannot happen for a validated, grounded model with
        positive stiffnesses; guarded against numerical near-singularity).
    """
    bodies = model.body_names
    inputs = model.input_names
    n, m = len(bodies), len(inputs)
    M = np.diag(mass_diagonal(model)).astype(float)
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    K0 = np.zeros((n, m))
    C0 = np.zeros((n, m))
    if not model.is_planar:
        _assemble_1d(model, K, C, K0, C0)
    else:
        for ln, (g, h) in zip(model.links, link_vectors(model), strict=True):
            k, c = ln.stiffness_n_per_m, ln.damping_n_s_per_m
            K += k * np.outer(g, g)
            C += c * np.outer(g, g)
            K0 += k * np.outer(g, h)
            C0 += c * np.outer(g, h)
    try:
        np.linalg.cholesky(K)
    except np.linalg.LinAlgError:
        raise ModelError(
            "stiffness matrix K is not positive definite (a body is not held to ground by springs)",
            model.source,
        ) from None
    gm = gravity_mass_kg(model) if model.is_planar else None
    return SystemMatrices(M, C, K, K0, C0, bodies, inputs, gm)


def _assemble_1d(model: Model, K, C, K0, C0) -> None:
    """The seed paper's rule (module docstring), in place: exact integer bookkeeping of
    today's 1-D models (bit-for-bit the matrices they always had)."""
    bi = {name: i for i, name in enumerate(model.body_names)}
    ii = {name: p for p, name in enumerate(model.input_names)}
    for ln in model.links:
        k, c = ln.stiffness_n_per_m, ln.damping_n_s_per_m
        a, b = ln.a, ln.b
        if a in ii:  # normalise: body first
            a, b = b, a
        i = bi[a]
        K[i, i] += k
        C[i, i] += c
        if b in bi:
            j = bi[b]
            K[j, j] += k
            C[j, j] += c
            K[i, j] -= k
            K[j, i] -= k
            C[i, j] -= c
            C[j, i] -= c
        else:
            p = ii[b]
            K0[i, p] += k
            C0[i, p] += c
