"""Monte Carlo of the measurement errors behind Figure 6: tracker noise and printed rounding.

Table 1's poses were measured with an optical tracker (NDI Polaris Vicra) that
records the platform's end points A and B; x_M, z_M and beta follow from them by
Eqs 9-10. How much of Figure 6 is measurement noise? Here the printed poses are
taken as the truth, A and B are reconstructed from them
(:func:`flexpanel.backbone.arc.platform_points`), independent Gaussian noise is added to each
coordinate of A and B, the pose is recomputed by Eqs 9-10, k is refitted to the noisy
poses (:func:`flexpanel.fit_k`: the calibration sees the noise too) and the IK is
rerun (:func:`flexpanel.backbone.ik.ik_percent_errors`). The spread of the errors over the
samples is the error bar of each Figure 6 point.

The same machinery, with a uniform perturbation of each printed value within half a
unit of its last printed digit, measures what Table 1's rounding alone can do.

Randomness comes only from the ``rng`` argument (a :class:`numpy.random.Generator`),
so a seed reproduces a run exactly. :func:`noise_study` is notebook 06's set of runs,
seeded, and its two result tables.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._checks import count, flag, names, nonnegative_array, one_dimensional, positive_scalar, real_array, real_scalar
from ..backbone.arc import platform_points
from ..backbone.ik import ik_percent_errors
from ..backbone.k import fit_k
from ..data import half_unit, paper_value
from ..data.tables import checked_pose_columns, checked_poses

__all__ = ["PerturbedErrors", "tracker_noise_montecarlo", "rounding_montecarlo", "noise_bands", "noise_summary",
           "noise_level_sweep", "noise_table", "noise_study", "NoiseStudy", "RUN_K_REFITTED", "RUN_K_FIXED",
           "TRACKER_SIGMA_MM", "SEED", "N_SAMPLES"]

#: Assumed tracker noise, mm RMS per coordinate (NDI Polaris Vicra class; an
#: assumption of this reproduction, not a number from the paper).
TRACKER_SIGMA_MM = 0.25
#: The noisy end points must keep their order along z (z_A - z_B > 0, which Eq 10's arctan assumes) by this many
#: standard deviations of the noise of z_A - z_B (sqrt(2) sigma): what bounds sigma for a table of poses.
ORDER_MARGIN_SD = 5.0
#: The seed and the number of samples of notebook 06's runs.
SEED = 20230104
N_SAMPLES = 4000


@dataclass(frozen=True)
class PerturbedErrors:
    """Figure 6's errors recomputed for perturbed copies of Table 1.

    Attributes
    ----------
    k : ndarray, shape (n_samples,)
        k used for each sample (mm/rad): refitted, or the nominal one.
    error_a, error_b : ndarray, shape (n_samples, n_poses)
        IK percent errors per sample and pose (signed).
    max_error : ndarray, shape (n_samples,)
        Largest |error| over both panels and all poses, per sample.
    nominal_k : float
        k fitted to the unperturbed table.
    nominal_a, nominal_b : ndarray, shape (n_poses,)
        The unperturbed errors (notebook 04's Figure 6).
    """

    k: np.ndarray
    error_a: np.ndarray
    error_b: np.ndarray
    max_error: np.ndarray
    nominal_k: float
    nominal_a: np.ndarray
    nominal_b: np.ndarray

    def probability_under(self, limit):
        """Share of samples whose maximum |error| is below ``limit`` (percent)."""
        return float(np.mean(self.max_error < limit))


def _table(table1, L_d):
    poses = checked_poses(table1, name="table1", L_d=L_d, needs="Figure 6's errors are those of measured poses")
    return poses.L_a, poses.L_b, (poses.x_M, poses.z_M, poses.beta)


def _check(rng, n_samples, refit_k):
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator (numpy.random.default_rng(seed)); got rng={rng!r}")
    count("n_samples", n_samples, 1)
    flag("refit_k", refit_k)


def _checked_sigma(sigma, z_A, z_B):
    """sigma (mm) >= 0, and small enough that the noisy end points keep their order along z (:data:`ORDER_MARGIN_SD`)."""
    sigma = real_scalar("sigma", nonnegative_array("sigma", sigma, "mm"))
    gap = float(np.min(z_A - z_B))
    largest = gap / (ORDER_MARGIN_SD * np.sqrt(2))
    if not sigma <= largest:
        raise ValueError(f"sigma = {sigma!r} mm is too large for these poses: Eq 10 takes z_A - z_B > 0, and its "
                         f"smallest value here, {gap:.4g} mm, must stay {ORDER_MARGIN_SD:g} standard deviations of its "
                         f"noise (sqrt(2) sigma) above 0, so sigma <= {largest:.4g} mm")
    return sigma


def _printed_decimals(table1):
    """``table1.attrs["decimals"]`` of x_M, z_M and beta_deg (:func:`flexpanel.read_table` records them)."""
    decimals = table1.attrs.get("decimals")
    if not isinstance(decimals, dict) or any(c not in decimals for c in ("x_M", "z_M", "beta_deg")):
        raise ValueError("table1.attrs['decimals'] must give the printed decimals of x_M, z_M and beta_deg "
                         f"(as flexpanel.load_table1 and flexpanel.read_table record them); got {decimals!r}")
    return {c: count(f"table1.attrs['decimals'][{c!r}]", decimals[c]) for c in ("x_M", "z_M", "beta_deg")}


def _errors(x_M, z_M, beta, L_a, L_b, nominal, *, L_d, refit_k):
    """IK errors for each row of perturbed poses (n_samples, n_poses)."""
    nominal_k = fit_k(L_a - L_b, nominal[2])
    nominal_a, nominal_b = ik_percent_errors(*nominal, L_a, L_b, k=nominal_k, L_d=L_d)
    ks = np.empty(x_M.shape[0])
    error_a, error_b = np.empty(x_M.shape), np.empty(x_M.shape)
    for sample in range(x_M.shape[0]):
        ks[sample] = fit_k(L_a - L_b, beta[sample]) if refit_k else nominal_k  # Eq 20, refitted
        try:
            error_a[sample], error_b[sample] = ik_percent_errors(
                x_M[sample], z_M[sample], beta[sample], L_a, L_b, k=ks[sample], L_d=L_d
            )
        except ValueError as error:
            raise ValueError(f"perturbed sample {sample} of the poses leaves the IK's range (Eqs 19-22), a "
                             f"perturbation too large for these poses: {error}") from None
    max_error = np.maximum(np.abs(error_a).max(axis=1), np.abs(error_b).max(axis=1))
    return PerturbedErrors(k=ks, error_a=error_a, error_b=error_b, max_error=max_error,
                           nominal_k=nominal_k, nominal_a=nominal_a, nominal_b=nominal_b)


def tracker_noise_montecarlo(table1, *, rng, n_samples=2000, sigma=TRACKER_SIGMA_MM, L_d, refit_k=True):
    """Figure 6's errors under Gaussian noise on the measured end points A and B.

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1`; its poses are taken as the true ones.
    rng : numpy.random.Generator, keyword-only
        The only source of randomness (``numpy.random.default_rng(seed)``).
    n_samples : int
        Noisy copies of the table.
    sigma : float
        Noise, mm RMS per coordinate of A and of B (independent, zero mean), >= 0, and small
        enough that the noisy end points keep their order along z (z_A > z_B, which Eq 10
        assumes) by :data:`ORDER_MARGIN_SD` standard deviations (11.8 mm for Table 1).
    L_d : float, keyword-only
        Platform width |AB| = panel separation (mm), > 0.
    refit_k : bool
        Refit k (Eq 20) to each noisy copy (default), or keep the nominal k.

    Returns
    -------
    PerturbedErrors

    Raises
    ------
    TypeError
        For an rng that is not a Generator, a non-integer n_samples or a non-bool refit_k.
    ValueError
        For n_samples < 1, sigma < 0 or too large for the poses, L_d <= 0, or a bad table
        (:func:`flexpanel.data.tables.checked_pose_columns`: named by column and row).

    Notes
    -----
    A and B from the pose (inverse of Eqs 9-10): M -+ (L_d/2)(sin beta, cos beta).
    Noisy pose: x_M, z_M = (A + B)/2 (Eq 9), beta = arctan((x_1 - x_2)/(z_1 - z_2))
    (Eq 10). The noise of the midpoint is then sigma/sqrt(2) per coordinate and that
    of beta about sqrt(2) sigma / L_d rad.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> run = tracker_noise_montecarlo(load_table1(), rng=np.random.default_rng(1), n_samples=200, L_d=210.0)
    >>> print(run.error_a.shape, f"{run.nominal_k:.2f} mm/rad")
    (200, 15) 210.41 mm/rad
    """
    _check(rng, n_samples, refit_k)
    L_d = positive_scalar("L_d", L_d, "mm")
    L_a, L_b, pose = _table(table1, L_d)
    (x_A, z_A), (x_B, z_B) = platform_points(*pose, L_d)
    sigma = _checked_sigma(sigma, z_A, z_B)
    noise = rng.normal(0.0, sigma, size=(4, n_samples, L_a.size))
    x_A, z_A, x_B, z_B = x_A + noise[0], z_A + noise[1], x_B + noise[2], z_B + noise[3]
    x_M, z_M = (x_A + x_B) / 2, (z_A + z_B) / 2  # Eq 9
    beta = np.arctan2(x_A - x_B, z_A - z_B)  # Eq 10 (z_1 - z_2 > 0 here)
    return _errors(x_M, z_M, beta, L_a, L_b, pose, L_d=L_d, refit_k=refit_k)


def rounding_montecarlo(table1, *, rng, n_samples=2000, L_d, refit_k=True):
    """Figure 6's errors when each printed x_M, z_M, beta is anywhere within its rounding.

    Each value is perturbed uniformly within +- half a unit of its last printed digit
    (``table1.attrs["decimals"]``: 0.005 mm and 0.005 deg for Table 1).

    Parameters and Returns as :func:`tracker_noise_montecarlo` (no sigma).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> run = rounding_montecarlo(load_table1(), rng=np.random.default_rng(1), n_samples=200, L_d=210.0)
    >>> print(f"{np.abs(run.error_a - run.nominal_a).max():.3f} percentage points at most")
    0.007 percentage points at most
    """
    _check(rng, n_samples, refit_k)
    L_d = positive_scalar("L_d", L_d, "mm")
    L_a, L_b, pose = _table(table1, L_d)
    decimals = _printed_decimals(table1)
    shape = (n_samples, L_a.size)
    x_M = pose[0] + rng.uniform(-1, 1, shape) * half_unit(decimals["x_M"])
    z_M = pose[1] + rng.uniform(-1, 1, shape) * half_unit(decimals["z_M"])
    beta = pose[2] + np.radians(rng.uniform(-1, 1, shape) * half_unit(decimals["beta_deg"]))
    return _errors(x_M, z_M, beta, L_a, L_b, pose, L_d=L_d, refit_k=refit_k)


def _checked_run(name, run):
    if not isinstance(run, PerturbedErrors):
        raise TypeError(f"{name} must be a PerturbedErrors (tracker_noise_montecarlo, rounding_montecarlo); "
                        f"got {type(run).__name__}")
    return run


def noise_bands(run, table1, *, quantiles=(2.5, 97.5)):
    """Per pose: the nominal errors and the quantile band of the perturbed ones.

    Returns
    -------
    pandas.DataFrame
        ``series``, ``L_b``, ``L_a``, and for each panel p in (a, b): ``error_p_pct``
        (nominal), ``median_p_pct``, ``low_p_pct``, ``high_p_pct`` (the two quantiles),
        ``sd_p_pct`` (standard deviation over the samples).
    """
    _checked_run("run", run)
    bounds = real_array("quantiles", quantiles)
    low, high = bounds if bounds.shape == (2,) else (np.nan, np.nan)
    if not 0 <= low < high <= 100:
        raise ValueError(f"quantiles must be two numbers with 0 <= low < high <= 100; got quantiles={quantiles!r}")
    table = checked_pose_columns(table1, ("series", "L_b", "L_a"), name="table1")
    if table["L_a"].size != run.error_a.shape[1]:
        raise ValueError(f"table1 has {table['L_a'].size} poses and run {run.error_a.shape[1]}: run must be of table1")
    out = {"series": table["series"].astype(int), "L_b": table["L_b"], "L_a": table["L_a"]}
    for panel, samples, nominal in (("a", run.error_a, run.nominal_a), ("b", run.error_b, run.nominal_b)):
        out[f"error_{panel}_pct"] = nominal
        out[f"median_{panel}_pct"] = np.median(samples, axis=0)
        out[f"low_{panel}_pct"], out[f"high_{panel}_pct"] = np.percentile(samples, [low, high], axis=0)
        out[f"sd_{panel}_pct"] = samples.std(axis=0, ddof=1)
    return pd.DataFrame(out)


#: Row labels of :func:`noise_summary` (``figures/ik_noise_summary.csv``), read by the report.
RUN_K_REFITTED = "k refitted"
RUN_K_FIXED = "k fixed"


def noise_summary(runs, *, sigma, seed, limit):
    """The maximum error's quantiles and the probability that it stays under ``limit``, per run.

    Parameters
    ----------
    runs : dict of str to PerturbedErrors
        Labelled runs (:data:`RUN_K_REFITTED`, :data:`RUN_K_FIXED`).
    sigma, seed, limit : float, int, float
        Recorded with the rows: the noise (mm), the seed and the bound (percent).

    Returns
    -------
    pandas.DataFrame
        ``run``, ``sigma_mm``, ``n_samples``, ``seed``, ``limit_pct``,
        ``max_error_p2.5_pct``, ``max_error_median_pct``, ``max_error_p97.5_pct``,
        ``p_max_under_limit``.
    """
    if not isinstance(runs, dict) or not runs:
        raise TypeError(f"runs must be a non-empty dict of labelled runs (PerturbedErrors); got {runs!r}")
    names("runs", list(runs))
    for name, run in runs.items():
        _checked_run(f"runs[{name!r}]", run)
    sigma = real_scalar("sigma", nonnegative_array("sigma", sigma, "mm"))
    seed, limit = count("seed", seed), positive_scalar("limit", limit, "%")
    return pd.DataFrame([
        {"run": name, "sigma_mm": sigma, "n_samples": run.max_error.size, "seed": seed, "limit_pct": limit,
         "max_error_p2.5_pct": np.percentile(run.max_error, 2.5), "max_error_median_pct": np.median(run.max_error),
         "max_error_p97.5_pct": np.percentile(run.max_error, 97.5), "p_max_under_limit": run.probability_under(limit)}
        for name, run in runs.items()
    ])


def noise_level_sweep(table1, levels, *, seed, n_samples, L_d, limit):
    """:func:`tracker_noise_montecarlo` at several noise levels (one seeded child generator each).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``sigma_mm``: ``median_max_error_pct``, ``p95_max_error_pct`` and
        ``P(max < limit)``.
    """
    levels = one_dimensional("levels", np.atleast_1d(nonnegative_array("levels", levels, "mm")))
    seed, limit = count("seed", seed), positive_scalar("limit", limit, "%")
    rows = []
    for level, child in zip(levels, np.random.SeedSequence(seed).spawn(len(levels))):
        run = tracker_noise_montecarlo(table1, rng=np.random.default_rng(child), n_samples=n_samples, sigma=level,
                                       L_d=L_d)
        rows.append({"sigma_mm": level, "median_max_error_pct": np.median(run.max_error),
                     "p95_max_error_pct": np.percentile(run.max_error, 95),
                     f"P(max < {limit:g} %)": run.probability_under(limit)})
    return pd.DataFrame(rows).set_index("sigma_mm")


def noise_table(bands, rounding_bands):
    """Per pose: the tracker-noise bands and the standard deviation from Table 1's rounding (``figures/ik_noise_montecarlo.csv``).

    Parameters
    ----------
    bands, rounding_bands : pandas.DataFrame
        :func:`noise_bands` of a tracker-noise run and of a rounding run.
    """
    for name, table in (("bands", bands), ("rounding_bands", rounding_bands)):
        checked_pose_columns(table, ("L_a", "L_b", "sd_a_pct", "sd_b_pct"), name=name)
    if len(bands) != len(rounding_bands):
        raise ValueError(f"bands has {len(bands)} rows and rounding_bands {len(rounding_bands)}: both must be "
                         "noise_bands of the same poses")
    out = bands.copy()
    for panel in "ab":
        out[f"rounding_sd_{panel}_pct"] = rounding_bands[f"sd_{panel}_pct"]
    return out


@dataclass(frozen=True)
class NoiseStudy:
    """Notebook 06's Monte Carlo (:func:`noise_study`): its runs, their bands and its two result tables.

    Attributes
    ----------
    runs : dict of str to PerturbedErrors
        Tracker noise of :data:`TRACKER_SIGMA_MM`, k refitted (:data:`RUN_K_REFITTED`) and
        k fixed (:data:`RUN_K_FIXED`), both drawn from the same seed.
    rounding : PerturbedErrors
        Table 1's rounding (:func:`rounding_montecarlo`, the seed + 1).
    bands, rounding_bands : pandas.DataFrame
        :func:`noise_bands` of the k-refitted tracker run and of the rounding run.
    summary : pandas.DataFrame
        :func:`noise_summary` of ``runs`` against the paper's bound (``figures/ik_noise_summary.csv``).
    per_pose : pandas.DataFrame
        :func:`noise_table` of the two bands (``figures/ik_noise_montecarlo.csv``).
    """

    runs: dict
    rounding: PerturbedErrors
    bands: pd.DataFrame
    rounding_bands: pd.DataFrame
    summary: pd.DataFrame
    per_pose: pd.DataFrame


def noise_study(table1, *, L_d, n_samples=N_SAMPLES, seed=SEED):
    """Tracker noise (k refitted and k fixed) and Table 1's rounding, seeded, with their tables.

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1`; its poses are taken as the true ones.
    L_d : float, keyword-only
        Platform width |AB| = panel separation (mm), > 0.
    n_samples : int, optional
        Samples of each run (default :data:`N_SAMPLES`; fewer for a quick test).
    seed : int, optional
        The tracker runs' seed; the rounding run's is ``seed + 1`` (default :data:`SEED`).

    Returns
    -------
    NoiseStudy

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> study = noise_study(load_table1(), L_d=210.0, n_samples=200)
    >>> study.summary["run"].tolist(), study.per_pose.shape
    (['k refitted', 'k fixed'], (15, 15))
    """
    seed = count("seed", seed)
    runs = {RUN_K_REFITTED: tracker_noise_montecarlo(table1, rng=np.random.default_rng(seed), n_samples=n_samples,
                                                     sigma=TRACKER_SIGMA_MM, L_d=L_d),
            RUN_K_FIXED: tracker_noise_montecarlo(table1, rng=np.random.default_rng(seed), n_samples=n_samples,
                                                  sigma=TRACKER_SIGMA_MM, L_d=L_d, refit_k=False)}
    rounding = rounding_montecarlo(table1, rng=np.random.default_rng(seed + 1), n_samples=n_samples, L_d=L_d)
    bands, rounding_bands = noise_bands(runs[RUN_K_REFITTED], table1), noise_bands(rounding, table1)
    return NoiseStudy(runs=runs, rounding=rounding, bands=bands, rounding_bands=rounding_bands,
                      summary=noise_summary(runs, sigma=TRACKER_SIGMA_MM, seed=seed,
                                            limit=paper_value("ik_under_2pct")),
                      per_pose=noise_table(bands, rounding_bands))
