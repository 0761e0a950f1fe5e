"""Radiation memory: impulse-response functions, Ogilvie's relation, state-space fit.

From the BEM coefficients ``A(w)``, ``B(w)`` of one degree of freedom this module builds
what the Cummins equation needs (model.md section 3):

* the retardation kernel ``k(t) = (2/pi) int_0^inf B(w) cos(w t) dw`` [1]_, with an
  analytic power-law high-frequency tail fitted to the end of the BEM grid (cutting the
  integral at the last BEM frequency changes the surge kernel at ``t = 0`` by tens of
  percent because the surge damping decays slowly);
* the infinite-frequency added mass consistent with ``A(w)`` and ``k(t)`` through
  Ogilvie's relation [2]_ ``A(w) = A_inf - (1/w) int_0^inf k(t) sin(w t) dt`` (the finite
  depth ``A_inf`` of a BEM can be a few percent off);
* a continuous-time state-space realisation ``s' = A_r s + B_r v``, ``F_rad = C_r s`` of
  the convolution ``int_0^t k(t - tau) v(tau) dtau``, identified from the sampled kernel
  by the eigensystem realisation algorithm (Kung's SVD of the Hankel matrix) [3]_ with
  the residues re-fitted by linear least squares on the kernel.

References
----------
.. [1] Cummins, W. E. (1962). The impulse response function and ship motions.
   Schiffstechnik 9, 101-109.
.. [2] Ogilvie, T. F. (1964). Recent progress toward the understanding and prediction of
   ship motions. 5th Symposium on Naval Hydrodynamics, Bergen, 3-128.
.. [3] Kung, S. Y. (1978). A new identification and model reduction algorithm via
   singular value decomposition. 12th Asilomar Conference, 705-714; see also
   Taghipour, R., Perez, T. and Moan, T. (2008). Hybrid frequency-time domain models for
   dynamic response analysis of marine structures. Ocean Engineering 35, 685-705.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

logger = logging.getLogger(__name__)

#: Upper end of the analytic tail integration [rad/s].
TAIL_OMEGA_MAX = 60.0


def _integrate(y: np.ndarray, x: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.trapezoid(y, x, axis=axis)


def damping_tail_exponent(omega: np.ndarray, damping: np.ndarray, fraction: float = 0.25) -> tuple[float, float]:
    """Fit ``B(w) = c w^-p`` to the upper ``fraction`` of the frequency grid.

    Parameters
    ----------
    omega : numpy.ndarray
        Array of shape (n_omega,), increasing [rad/s].
    damping : numpy.ndarray
        Array of shape (n_omega,) [N s/m].
    fraction : float
        Share of the grid (from the top) used for the fit.

    Returns
    -------
    c : float
        Coefficient [N s/m (rad/s)^p].
    p : float
        Decay exponent [-], clipped to [1, 12].
    """
    n = max(4, int(round(fraction * len(omega))))
    w, b = omega[-n:], damping[-n:]
    good = b > 0
    if good.sum() < 3:
        return 0.0, 2.0
    p = -np.polyfit(np.log(w[good]), np.log(b[good]), 1)[0]
    p = float(np.clip(p, 1.0, 12.0))
    c = float(damping[-1] * omega[-1] ** p)
    return c, p


def extended_damping(omega: np.ndarray, damping: np.ndarray, *, tail: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Damping on a grid from 0 to :data:`TAIL_OMEGA_MAX` with the power-law tail.

    ``B(0) = 0`` is prepended (true for a floating or submerged body in finite or infinite
    depth) and, if ``tail``, ``B = c w^-p`` is appended above the last BEM frequency.

    Returns
    -------
    omega_ext, damping_ext : numpy.ndarray
        Arrays of shape (n_ext,) [rad/s], [N s/m].
    """
    w = np.asarray(omega, dtype=float)
    b = np.asarray(damping, dtype=float)
    if w[0] > 0:
        w, b = np.concatenate([[0.0], w]), np.concatenate([[0.0], b])
    if tail:
        c, p = damping_tail_exponent(omega, damping)
        dw = min(np.min(np.diff(omega)), 0.02)
        wt = np.arange(w[-1] + dw, TAIL_OMEGA_MAX, dw)
        w, b = np.concatenate([w, wt]), np.concatenate([b, c * wt**-p])
    return w, b


def retardation_kernel(omega: np.ndarray, damping: np.ndarray, t: np.ndarray, *, tail: bool = True) -> np.ndarray:
    """Radiation impulse-response (retardation) kernel ``k(t)``.

    Parameters
    ----------
    omega : numpy.ndarray
        BEM frequencies, array of shape (n_omega,) [rad/s].
    damping : numpy.ndarray
        Radiation damping, array of shape (n_omega,) [N s/m].
    t : numpy.ndarray
        Times, array of shape (n_t,) [s].
    tail : bool
        Add the fitted high-frequency tail (default) or cut at the last BEM frequency.

    Returns
    -------
    numpy.ndarray
        ``k(t) = (2/pi) int_0^inf B(w) cos(w t) dw``, array of shape (n_t,) [N/m].
    """
    w, b = extended_damping(omega, damping, tail=tail)
    out = np.empty(len(t))
    for i0 in range(0, len(t), 256):  # chunk to bound memory
        tt = np.asarray(t[i0 : i0 + 256])[:, None]
        out[i0 : i0 + 256] = 2.0 / np.pi * _integrate(b[None, :] * np.cos(w[None, :] * tt), w, axis=1)
    return out


def kernel_to_frequency(t: np.ndarray, kernel: np.ndarray, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fourier transforms of a kernel: damping and added-mass deficit it implies.

    Returns
    -------
    damping : numpy.ndarray
        ``int_0^T k cos(w t) dt``, shape (n_omega,) [N s/m].
    mass_deficit : numpy.ndarray
        ``(1/w) int_0^T k sin(w t) dt`` = ``A_inf - A(w)``, shape (n_omega,) [kg].
    """
    wt = np.asarray(omega)[:, None] * np.asarray(t)[None, :]
    b = _integrate(kernel[None, :] * np.cos(wt), t, axis=1)
    a = _integrate(kernel[None, :] * np.sin(wt), t, axis=1) / np.asarray(omega)
    return b, a


def ogilvie_added_mass_inf(
    omega: np.ndarray, added_mass: np.ndarray, t: np.ndarray, kernel: np.ndarray, *, band: tuple[float, float] | None = None
) -> tuple[float, float]:
    """Infinite-frequency added mass from Ogilvie's relation.

    ``A_inf = A(w) + (1/w) int_0^inf k(t) sin(w t) dt`` holds at every ``w``; the mean over
    the band is returned with its spread (a consistency measure of the BEM data).

    Parameters
    ----------
    omega : numpy.ndarray
        Array of shape (n_omega,) [rad/s].
    added_mass : numpy.ndarray
        Array of shape (n_omega,) [kg].
    t, kernel : numpy.ndarray
        Kernel samples, arrays of shape (n_t,) [s], [N/m].
    band : (float, float), optional
        Frequencies used [rad/s]; default: the upper two thirds of the grid.

    Returns
    -------
    a_inf : float
        [kg]
    spread : float
        Standard deviation of the per-frequency estimates divided by ``a_inf`` [-].
    """
    omega = np.asarray(omega)
    if band is None:
        band = (omega[0] + (omega[-1] - omega[0]) / 3.0, omega[-1])
    sel = (omega >= band[0]) & (omega <= band[1])
    _, deficit = kernel_to_frequency(t, kernel, omega[sel])
    est = np.asarray(added_mass)[sel] + deficit
    a_inf = float(np.mean(est))
    return a_inf, float(np.std(est) / abs(a_inf)) if a_inf else 0.0


@dataclass(frozen=True)
class StateSpace:
    """Real continuous-time state-space model of one radiation convolution.

    ``s' = a s + b v``, ``F_rad = c . s + d v``; impulse response ``c exp(a t) b = k(t)``.
    The model is passive (``Re K(i w) >= 0`` at every frequency): an unconstrained fit of
    the kernel errs by about 1 % of ``k(0)`` and so, where the true damping is nearly zero
    (the surge resonance of a taut-moored buoy at 0.1 rad/s) or small (heave at low
    frequency), would make ``Re K`` negative and the mode grow. The residues are therefore
    fitted under the linear constraints ``Re K(i w_j) >= 0`` (residue perturbation of
    passivity enforcement in rational macromodels [4]_); ``d >= 0`` is a direct damping
    that takes up any round-off violation left (0 for the reference devices).

    References
    ----------
    .. [4] Gustavsen, B. and Semlyen, A. (2001). Enforcing passivity for admittance
       matrices approximated by rational functions. IEEE Trans. Power Systems 16, 97-104.

    Attributes
    ----------
    a : numpy.ndarray
        Array of shape (n, n) [1/s].
    b : numpy.ndarray
        Array of shape (n,) [-].
    c : numpy.ndarray
        Array of shape (n,) [N/m].
    kernel_error : float
        Relative L2 error of the fitted kernel against the sampled kernel [-].
    d : float
        Direct (feed-through) damping added for passivity [N s/m].
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    kernel_error: float
    d: float = 0.0

    @property
    def order(self) -> int:
        """Number of states."""
        return len(self.b)

    def impulse_response(self, t: np.ndarray) -> np.ndarray:
        """Kernel of the fitted model at times ``t`` [s], shape (n_t,) [N/m]."""
        lam, vec = np.linalg.eig(self.a)
        left = self.c @ vec
        right = np.linalg.solve(vec, self.b)
        return np.real((left * right)[None, :] * np.exp(np.outer(t, lam))).sum(axis=1)

    def transfer(self, omega: np.ndarray) -> np.ndarray:
        """Frequency response ``K(i w) = c (i w - a)^-1 b`` = ``B(w) + i w (A(w) - A_inf)``."""
        eye = np.eye(self.order)
        return self.d + np.array([self.c @ np.linalg.solve(1j * w * eye - self.a, self.b) for w in np.atleast_1d(omega)])


def _modal_basis(t: np.ndarray, poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real modal basis of the kernel and the real part of its transfer functions.

    Returns the kernel basis (n_t, n_coef) and ``Re K_basis(i w)`` on
    :data:`PASSIVITY_OMEGA` (n_w, n_coef); the kernel and ``Re K`` are linear in the
    coefficients, so passivity is a set of linear inequalities on them.
    """
    s_w = 1j * PASSIVITY_OMEGA[:, None]
    cols, trans = [], []
    for lam in poles:
        e = np.exp(lam * t)
        if abs(lam.imag) > 1e-12:
            # Re(r e^{lam t}) with r = a + i b is a Re(e) - b Im(e); int e^{-iwt} e^{lam t} = 1/(iw - lam)
            cols += [e.real, -e.imag]
            trans += [0.5 * (1 / (s_w[:, 0] - lam) + 1 / (s_w[:, 0] - np.conj(lam))),
                      0.5 * (1j / (s_w[:, 0] - lam) - 1j / (s_w[:, 0] - np.conj(lam)))]
        else:
            cols += [e.real]
            trans += [1 / (s_w[:, 0] - lam.real)]
    return np.column_stack(cols), np.column_stack(trans).real


def _modal_fit(t: np.ndarray, k: np.ndarray, poles: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares residues for fixed poles, constrained to a passive model.

    Minimises the kernel error subject to ``Re K(i w) >= 0`` on :data:`PASSIVITY_OMEGA`
    (residue perturbation [4]_, solved as a small linearly constrained least-squares
    problem by SLSQP from the unconstrained solution).
    """
    from scipy.optimize import minimize

    m, g = _modal_basis(t, poles)
    coef, *_ = np.linalg.lstsq(m, k, rcond=None)
    scale = max(np.max(np.abs(g @ coef)), 1e-300)
    if np.min(g @ coef) < -1e-9 * scale:
        mtm, mtk = m.T @ m, m.T @ k
        norm = float(k @ k)

        def fun(c):
            r = c @ mtm @ c - 2 * c @ mtk + norm
            return r / norm, (2 * mtm @ c - 2 * mtk) / norm

        res = minimize(fun, coef, jac=True, method="SLSQP",
                       constraints=[{"type": "ineq", "fun": lambda c: g @ c / scale, "jac": lambda c: g / scale}],
                       options={"maxiter": 500, "ftol": 1e-12})
        coef = res.x
    err = float(np.linalg.norm(m @ coef - k) / max(np.linalg.norm(k), 1e-300))
    return coef, err


#: Frequencies on which the passivity of a fitted radiation model is enforced [rad/s].
PASSIVITY_OMEGA = np.concatenate([np.geomspace(1e-3, 0.1, 40, endpoint=False), np.linspace(0.1, 10.0, 500)])


def min_real_part(model: "StateSpace") -> float:
    """Smallest ``Re K(i w)`` of a model on :data:`PASSIVITY_OMEGA` [N s/m].

    A negative value means the radiation model would generate energy at that frequency.
    """
    return float(np.min(model.transfer(PASSIVITY_OMEGA).real))


def fit_state_space(
    t: np.ndarray,
    kernel: np.ndarray,
    *,
    tolerance: float = 0.01,
    max_order: int = 16,
    sample_step: float = 0.2,
    max_rate: float = 20.0,
) -> StateSpace:
    """Fit a stable real state-space model to a sampled retardation kernel.

    Parameters
    ----------
    t : numpy.ndarray
        Uniform times from 0, array of shape (n_t,) [s].
    kernel : numpy.ndarray
        ``k(t)``, array of shape (n_t,) [N/m].
    tolerance : float
        Target relative L2 kernel error; the smallest order reaching it is returned.
    max_order : int
        Largest model order tried.
    sample_step : float
        Step of the kernel samples in the Hankel matrix [s].
    max_rate : float
        Poles with ``|lambda|`` above this [1/s] are discarded (they would force a tiny
        explicit time step and carry no energy in the wave band).

    Returns
    -------
    StateSpace
    """
    t = np.asarray(t, dtype=float)
    k = np.asarray(kernel, dtype=float)
    stride = max(1, int(round(sample_step / (t[1] - t[0]))))
    delta = stride * (t[1] - t[0])
    ks = k[::stride]
    # trim the negligible tail so the Hankel matrix sees the dynamics
    mag = np.abs(ks)
    last = np.nonzero(mag > 1e-4 * mag.max())[0][-1]
    ks = ks[: max(last + 1, 2 * max_order + 4)]
    nr = len(ks) // 2
    hankel = np.array([ks[i : i + nr] for i in range(nr)])
    shifted = np.array([ks[i + 1 : i + 1 + nr] for i in range(nr)])
    u, s, vt = np.linalg.svd(hankel)
    best = None
    for order in range(2, max_order + 1):
        sq = np.sqrt(s[:order])
        ad = (u[:, :order] / sq).T @ shifted[: nr, : nr] @ (vt[:order].T / sq)
        mu = np.linalg.eigvals(ad)
        mu = mu[(np.abs(mu) < 1.0) & (np.abs(mu) > 1e-8)]
        lam = np.log(mu.astype(complex)) / delta
        # keep one of each conjugate pair, real poles as real, drop aliased/too fast poles
        keep = []
        for p in lam:
            if abs(p) > max_rate or p.real >= 0:
                continue
            if abs(p.imag) < 1e-9 * max(1.0, abs(p)):
                keep.append(complex(p.real, 0.0))
            elif p.imag > 0 and abs(p.imag - np.pi / delta) > 1e-6:
                keep.append(p)
        if not keep:
            continue
        poles = np.array(keep)
        coef, err = _modal_fit(t, k, poles)
        if best is None or err < best[2] - 1e-12:
            best = (poles, coef, err)
        if err < tolerance:
            break
    if best is None:
        raise RuntimeError("state-space fit of the radiation kernel found no stable poles")
    poles, coef, err = best
    blocks_a, vec_b, vec_c = [], [], []
    i = 0
    for lam in poles:
        if abs(lam.imag) > 1e-12:
            a_re, a_im = coef[i], coef[i + 1]
            i += 2
            # Re((a_re + i a_im) e^{lam t}) = e^{s t}(a_re cos wt - a_im sin wt)
            blocks_a.append(np.array([[lam.real, -lam.imag], [lam.imag, lam.real]]))
            vec_b += [1.0, 0.0]
            vec_c += [a_re, -a_im]
        else:
            blocks_a.append(np.array([[lam.real]]))
            vec_b += [1.0]
            vec_c += [coef[i]]
            i += 1
    n = sum(b.shape[0] for b in blocks_a)
    a = np.zeros((n, n))
    j = 0
    for blk in blocks_a:
        m = blk.shape[0]
        a[j : j + m, j : j + m] = blk
        j += m
    model = StateSpace(a=a, b=np.array(vec_b), c=np.array(vec_c), kernel_error=err)
    d = max(0.0, -min_real_part(model))  # what the constrained fit left (round-off level)
    model = StateSpace(a=a, b=model.b, c=model.c, kernel_error=err, d=d)
    logger.debug("radiation state space: order %d, kernel error %.3g, passivity d %.3g", model.order, err, d)
    return model


@dataclass(frozen=True)
class HydroModel:
    """Everything the Cummins equation needs from the BEM, per degree of freedom.

    Built by :func:`hydro_model` from the dataset of :func:`moorfat.hydro.bem.solve_bem`.
    Picklable plain data, so it can be shipped to workers.

    Attributes
    ----------
    omega : numpy.ndarray
        BEM frequencies, shape (n_omega,) [rad/s].
    added_mass, radiation_damping : numpy.ndarray
        Shape (n_omega, 2) [kg], [N s/m]; columns surge, heave.
    excitation : numpy.ndarray
        Complex, shape (n_omega, 2) [N/m], exp(+i w t) convention.
    added_mass_inf : numpy.ndarray
        Shape (2,) [kg], from Ogilvie's relation (consistent with the kernel).
    added_mass_inf_bem : numpy.ndarray
        Shape (2,) [kg], the BEM's own value (for reference).
    kernel_time, kernel : numpy.ndarray
        Shapes (n_t,), (n_t, 2) [s], [N/m].
    state_space : tuple of StateSpace
        (surge, heave).
    attrs : dict
        Provenance (depth, immersion, rho, g, mesh).
    """

    omega: np.ndarray
    added_mass: np.ndarray
    radiation_damping: np.ndarray
    excitation: np.ndarray
    added_mass_inf: np.ndarray
    added_mass_inf_bem: np.ndarray
    kernel_time: np.ndarray
    kernel: np.ndarray
    state_space: tuple
    attrs: dict

    def excitation_at(self, omega: np.ndarray) -> np.ndarray:
        """Excitation force per unit amplitude at arbitrary frequencies.

        Linear interpolation of real and imaginary parts; below the grid the lowest BEM
        value is held, above it the force is zero.

        Returns
        -------
        numpy.ndarray
            Complex, shape (n, 2) [N/m].
        """
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        out = np.zeros((len(w), 2), dtype=complex)
        for j in range(2):
            f = self.excitation[:, j]
            re = np.interp(w, self.omega, f.real, left=f[0].real, right=0.0)
            im = np.interp(w, self.omega, f.imag, left=f[0].imag, right=0.0)
            out[:, j] = re + 1j * im
        return out

    def coefficients_at(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Added mass and damping interpolated at ``omega``; shapes (n, 2) [kg], [N s/m]."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        a = np.column_stack([np.interp(w, self.omega, self.added_mass[:, j]) for j in range(2)])
        b = np.column_stack([np.interp(w, self.omega, self.radiation_damping[:, j]) for j in range(2)])
        return a, b


def hydro_model(
    bem: "xarray.Dataset",  # noqa: F821
    *,
    kernel_duration: float = 60.0,
    kernel_step: float = 0.05,
    tolerance: float = 0.01,
) -> HydroModel:
    """Build the time-domain hydrodynamic model from BEM coefficients.

    Parameters
    ----------
    bem : xarray.Dataset
        Output of :func:`moorfat.hydro.bem.solve_bem` (variables ``added_mass``,
        ``radiation_damping``, ``excitation_force`` over ``omega`` x ``dof``).
    kernel_duration : float
        Length of the tabulated kernel [s] (it dies out in about 20 s for the sphere).
    kernel_step : float
        Kernel sampling step [s].
    tolerance : float
        Relative kernel error target of the state-space fit.

    Returns
    -------
    HydroModel
    """
    omega = np.asarray(bem["omega"].values, dtype=float)
    dofs = ["surge", "heave"]
    a = np.column_stack([bem["added_mass"].sel(dof=d).values for d in dofs]).astype(float)
    b = np.column_stack([bem["radiation_damping"].sel(dof=d).values for d in dofs]).astype(float)
    f = np.column_stack([bem["excitation_force"].sel(dof=d).values for d in dofs]).astype(complex)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b)) and np.all(np.isfinite(f))):
        raise ValueError("BEM coefficients contain NaN or inf; check the frequency grid and mesh")
    if "added_mass_inf_bem" in bem:
        a_bem = np.array([float(bem["added_mass_inf_bem"].sel(dof=d)) for d in dofs])
    else:
        a_bem = np.full(2, np.nan)
    t = np.arange(0.0, kernel_duration + 0.5 * kernel_step, kernel_step)
    kernels = np.column_stack([retardation_kernel(omega, b[:, j], t) for j in range(2)])
    a_inf = np.array([ogilvie_added_mass_inf(omega, a[:, j], t, kernels[:, j])[0] for j in range(2)])
    ss = tuple(fit_state_space(t, kernels[:, j], tolerance=tolerance) for j in range(2))
    attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in bem.attrs.items()}
    return HydroModel(
        omega=omega,
        added_mass=a,
        radiation_damping=b,
        excitation=f,
        added_mass_inf=a_inf,
        added_mass_inf_bem=a_bem,
        kernel_time=t,
        kernel=kernels,
        state_space=ss,
        attrs=attrs,
    )
