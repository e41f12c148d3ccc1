"""The headline table: each of the paper's headline numbers beside this project's value (METHOD section 8).

One row per claim of the paper's abstract and section IV: knee and thigh normalised RMSE (6.78 %, 8.71 %),
Pearson r (0.985 knee, 0.963 thigh), 100 % phase accuracy at every rate from 25 to 150 Hz, no effect of noise
below sigma 1 deg, and progress RMSE within 2.4 % up to sigma 3 deg. Each row gives the project's value, its
spread over seeds (sample SD over model seeds for the angles and rates, over noise seeds for the sweep), whether
the claim holds, the data source (synthetic or raw) and the trials the run skipped.

"Holds" means at least as good as the paper: an error at most the paper's, a correlation or accuracy at least
the paper's; the two noise claims are tested as stated (see :func:`noise_claims`). A prediction row (the angle
claims) carries the training trials' mean trajectory beside the network (``baseline_value``) and holds only
when the network also beats it: a curve that is the same for every trial says nothing about the method.

On real crossings (:func:`real_claims`, when the real-data tables exist): beside each phase claim, the same
claim measured on the Xu 2025 crossings (``real_phase.csv``: the paper's estimator and the new ``tracker`` when
present; the leave-one-out reference for all subjects and for the held-out ones, the perturbed reference for
all) and on the Awinda laps (``real_imu_phase.csv``: raw 40 Hz thigh, real sensor noise). Their ``source``
names the data set.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError
from obstacle_phase.sim.experiments import summarise_noise

COLUMNS = ["claim", "paper_value", "project_value", "project_sd", "baseline_value", "unit", "holds", "source",
           "detail"]


def _sd(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.std(x, ddof=1)) if x.size > 1 else 0.0


def angle_claims(angle_acc: pd.DataFrame, paper_cfg, path: str = "angle_accuracy.csv") -> list[dict]:
    """Rows for the angle claims from the ``evaluate`` rule's table (``obstacle_phase.model.stages``).

    That table has one row per joint (``thigh``/``knee``) with ``nrmse_pct_mean``/``_sd``, ``r_mean``/``_sd``,
    ``r2_mean`` and ``n_seeds`` (mean and sample SD over model seeds). A per-seed table (``joint``,
    ``nrmse_pct``, ``r``, one row per seed) is accepted too and reduced the same way. The paper writes r^2 but
    reports r-like values (METHOD section 7): r is compared, r^2 stated in the detail.
    """
    cols = set(angle_acc.columns)
    if "joint" not in cols:
        raise DataError(f"{path}: column 'joint' missing (expected one row per joint)")
    summary = {"nrmse_pct_mean", "nrmse_pct_sd", "r_mean", "r_sd"} <= cols
    if not summary and not {"nrmse_pct", "r"} <= cols:
        raise DataError(f"{path}: columns: expected nrmse_pct_mean/_sd and r_mean/_sd per joint (or nrmse_pct "
                        f"and r per seed), got {sorted(cols)}")

    def stat(joint: str, key: str) -> tuple[float, float, int, str]:
        g = angle_acc[angle_acc["joint"] == joint]
        if g.empty:
            raise DataError(f"{path}: joint: expected a '{joint}' row, found none")
        if summary:
            r = g.iloc[0]
            n = int(r["n_seeds"]) if "n_seeds" in g.columns else 1
            r2 = f"; r^2 {float(r['r2_mean']):.4g}" if "r2_mean" in g.columns else ""
            return float(r[f"{key}_mean"]), float(r[f"{key}_sd"]), n, r2
        v = g[key].to_numpy(float)
        return float(v.mean()), _sd(v), int(v.size), ""

    rows = []
    spec = [("knee", "nrmse_pct", paper_cfg.knee_nrmse_pct, "knee angle normalised RMSE", "% of range",
             False),
            ("thigh", "nrmse_pct", paper_cfg.thigh_nrmse_pct, "thigh angle normalised RMSE",
             "% of range", False),
            ("knee", "r", paper_cfg.knee_r, "knee angle Pearson r", "r", True),
            ("thigh", "r", paper_cfg.thigh_r, "thigh angle Pearson r", "r", True)]
    for joint, key, paper, claim, unit, higher_better in spec:
        v, sd, n, r2 = stat(joint, key)
        holds = bool(v >= paper if higher_better else v <= paper)
        detail = f"test trials, mean over {n} model seed(s){r2 if key == 'r' else ''}"
        base = np.nan
        g = angle_acc[angle_acc["joint"] == joint]
        if f"mean_{key}" in g.columns:
            # the training trials' mean trajectory predicts the same curve for every trial: a prediction
            # holds only when it also beats that
            base = float(g.iloc[0][f"mean_{key}"])
            beats = bool(v > base if higher_better else v < base)
            holds = holds and beats
            detail += (f"; training-mean trajectory {base:.4g}: the network "
                       f"{'beats' if beats else 'does NOT beat'} it")
            if "pred_peak_sd_deg" in g.columns and key == "nrmse_pct":
                detail += (f"; SD of the {joint} peaks predicted {float(g.iloc[0]['pred_peak_sd_deg']):.3g} deg, "
                           f"true {float(g.iloc[0]['true_peak_sd_deg']):.3g}")
        else:
            detail += "; no training-mean baseline in the table (cannot say the network beats it)"
            holds = False
        rows.append({"claim": claim, "paper_value": paper, "project_value": v, "project_sd": sd,
                     "baseline_value": base, "unit": unit, "holds": holds, "detail": detail})
    return rows


def rate_claim(rate_acc: pd.DataFrame, rate_cfg, paper_cfg, method: str = "estimator") -> dict:
    """100 % phase accuracy at every simulated rate: the method's worst rate (mean over model seeds)."""
    est = rate_acc[rate_acc["method"] == method]
    if est.empty:
        raise DataError(f"rate_accuracy.csv: method: expected '{method}' rows, found none")
    w = est.loc[est["accuracy"].idxmin()]
    lo, hi = est["rate_hz"].min(), est["rate_hz"].max()
    return {"claim": f"phase accuracy at every rate {lo:g}-{hi:g} Hz (worst rate)",
            "paper_value": 100.0 * paper_cfg.rate_accuracy, "project_value": 100.0 * float(w["accuracy"]),
            "project_sd": 100.0 * float(w["accuracy_sd"]), "unit": "% of updates",
            "holds": bool(float(w["accuracy"]) >= paper_cfg.rate_accuracy - 1e-12),
            "detail": (f"worst at {w['rate_hz']:g} Hz; tolerance {100 * rate_cfg.tolerance:g} % of the cycle; "
                       f"latency {w['latency_mode']}; {int(w['n_skipped'])} samples skipped"
                       + ("; network inputs sampled at each rate" if bool(w.get("inputs_streamed", False)) else ""))}


def noise_claims(sweep: pd.DataFrame, noise_cfg, paper_cfg, method: str = "estimator") -> list[dict]:
    """The two noise claims, from the method's per-sigma progress RMSE (mean over noise seeds).

    - "No effect below sigma 1": the largest rise of the RMSE over its value at the lowest level, among the
      levels below ``paper.noise_no_effect_below_sigma_deg``, is at most ``paper.noise_no_effect_tolerance``.
    - "Within 2.4 % up to sigma 3": the largest RMSE over every level is at most ``paper.noise_progress_rmse_max``.
    """
    summ = summarise_noise(sweep, noise_cfg.tolerance)
    est = summ[summ["method"] == method].sort_values("sigma_deg")
    if est.empty:
        raise DataError(f"noise_sweep.csv: method: expected '{method}' rows, found none")
    base = est.iloc[0]
    below = est[est["sigma_deg"] < paper_cfg.noise_no_effect_below_sigma_deg]
    rows = []
    if below.empty:
        raise DataError(f"noise_sweep.csv: sigma_deg: expected a level below "
                        f"{paper_cfg.noise_no_effect_below_sigma_deg} deg, lowest is {base['sigma_deg']}")
    rise = below["progress_rmse"] - base["progress_rmse"]
    wi = rise.idxmax()
    rows.append({
        "claim": f"no effect of noise below sigma {paper_cfg.noise_no_effect_below_sigma_deg:g} deg "
                 "(largest RMSE rise over the lowest level)",
        "paper_value": 0.0, "project_value": 100.0 * float(rise.max()),
        "project_sd": 100.0 * float(below.loc[wi, "progress_rmse_sd"]), "unit": "% of cycle",
        "holds": bool(rise.max() <= paper_cfg.noise_no_effect_tolerance),
        "detail": (f"{len(below)} levels from {base['sigma_deg']:g} deg; worst at {below.loc[wi, 'sigma_deg']:g} "
                   f"deg; holds if <= {100 * paper_cfg.noise_no_effect_tolerance:g} %"),
    })
    w = est.loc[est["progress_rmse"].idxmax()]
    top = est["sigma_deg"].max()
    rows.append({
        "claim": f"progress RMSE within {100 * paper_cfg.noise_progress_rmse_max:g} % up to sigma {top:g} deg "
                 "(worst level)",
        "paper_value": 100.0 * paper_cfg.noise_progress_rmse_max, "project_value": 100.0 * float(w["progress_rmse"]),
        "project_sd": 100.0 * float(w["progress_rmse_sd"]), "unit": "% of cycle",
        "holds": bool(w["progress_rmse"] <= paper_cfg.noise_progress_rmse_max),
        "detail": f"worst at {w['sigma_deg']:g} deg over {len(est)} levels x {int(w['n_seeds'])} noise seeds",
    })
    return rows


#: methods whose real-crossing rows the headline shows: the paper's estimator and the new method
REAL_METHODS = ("estimator", "tracker")
XU_SOURCE = "real: Xu 2025 crossings 75-300 mm"
AWINDA_SOURCE = "real: Awinda laps (40 Hz IMU)"


def _real_rows(real: pd.DataFrame, path: str):
    need = {"split", "subjects", "rate_hz", "sigma_deg", "reference", "method", "progress_rmse", "accuracy"}
    missing = sorted(need - set(real.columns))
    if missing:
        raise DataError(f"{path}: column(s) {missing} missing (expected the real-crossing table)")
    shown = [("loo_mean", "all"), ("loo_mean", "held_out"), ("loo_perturbed", "all")]
    for method in REAL_METHODS:
        for ref, split in shown:
            g = real[(real["method"] == method) & (real["reference"] == ref) & (real["split"] == split)]
            if len(g):
                yield method, ref, split, g


def real_claims(real: pd.DataFrame | None, paper_cfg, imu: pd.DataFrame | None = None,
                path: str = "real_phase.csv", imu_path: str = "real_imu_phase.csv") -> dict[str, list[dict]]:
    """Rows "on real crossings" for each phase claim: ``{"rate": [...], "no_effect": [...], "rmse": [...]}``.

    From ``real`` (the real-crossing table): the worst accuracy over the rates at its lowest sigma; at its
    noise rate (the rate with the most sigma levels), the largest RMSE rise over the lowest level below
    ``paper.noise_no_effect_below_sigma_deg`` and the largest RMSE over every level; per method of
    :data:`REAL_METHODS` present, reference and split. From ``imu`` (the Awinda table, ``leg == "all"``
    rows): accuracy and RMSE of the raw 40 Hz streams. Spreads are not given (one noise draw per trial).
    """
    out: dict[str, list[dict]] = {"rate": [], "no_effect": [], "rmse": []}
    refs = {"loo_mean": "leave-one-out mean reference", "loo_perturbed": "perturbed reference"}
    if real is not None and len(real):
        for method, ref, split, g in _real_rows(real, path):
            subjects = str(g["subjects"].iloc[0])
            src = f"{XU_SOURCE}, {'held-out ' if split == 'held_out' else ''}{subjects}"
            who = f"{method}, {refs.get(ref, ref)}, {subjects}"
            tol = float(g["tolerance"].iloc[0]) if "tolerance" in g.columns else float("nan")
            s0 = g[g["sigma_deg"] == g["sigma_deg"].min()]
            w = s0.loc[s0["accuracy"].idxmin()]
            lo, hi = s0["rate_hz"].min(), s0["rate_hz"].max()
            out["rate"].append({
                "claim": f"  on real crossings: accuracy at every rate {lo:g}-{hi:g} Hz (worst rate; {who})",
                "paper_value": 100.0 * paper_cfg.rate_accuracy, "project_value": 100.0 * float(w["accuracy"]),
                "project_sd": np.nan, "unit": "% of updates",
                "holds": bool(float(w["accuracy"]) >= paper_cfg.rate_accuracy - 1e-12),
                "detail": f"worst at {w['rate_hz']:g} Hz, sigma {w['sigma_deg']:g} deg; tolerance {100 * tol:g} % "
                          f"of the swing; {int(w.get('n_trials', 0))} trials", "source": src})
            noise_rate = g.groupby("rate_hz")["sigma_deg"].nunique().idxmax()
            n = g[g["rate_hz"] == noise_rate].sort_values("sigma_deg")
            below = n[n["sigma_deg"] < paper_cfg.noise_no_effect_below_sigma_deg]
            if len(below):
                rise = below["progress_rmse"] - n["progress_rmse"].iloc[0]
                wi = rise.idxmax()
                out["no_effect"].append({
                    "claim": f"  on real crossings: largest RMSE rise below sigma "
                             f"{paper_cfg.noise_no_effect_below_sigma_deg:g} deg ({who})",
                    "paper_value": 0.0, "project_value": 100.0 * float(rise.max()), "project_sd": np.nan,
                    "unit": "% of swing", "holds": bool(rise.max() <= paper_cfg.noise_no_effect_tolerance),
                    "detail": f"at {noise_rate:g} Hz, {len(below)} levels from {n['sigma_deg'].iloc[0]:g} deg; "
                              f"worst at {n.loc[wi, 'sigma_deg']:g} deg", "source": src})
            wr = n.loc[n["progress_rmse"].idxmax()]
            out["rmse"].append({
                "claim": f"  on real crossings: progress RMSE up to sigma {n['sigma_deg'].max():g} deg (worst "
                         f"level; {who})",
                "paper_value": 100.0 * paper_cfg.noise_progress_rmse_max,
                "project_value": 100.0 * float(wr["progress_rmse"]), "project_sd": np.nan, "unit": "% of swing",
                "holds": bool(wr["progress_rmse"] <= paper_cfg.noise_progress_rmse_max),
                "detail": f"worst at {wr['sigma_deg']:g} deg, {noise_rate:g} Hz, over {len(n)} levels",
                "source": src})
    if imu is not None and len(imu):
        for col in ("leg", "method", "progress_rmse", "accuracy"):
            if col not in imu.columns:
                raise DataError(f"{imu_path}: column '{col}' missing (expected the Awinda table)")
        # which legs and roles the crossings had (the Awinda laps: every crossing leads, sim.real)
        per = imu[imu["leg"] != "all"]
        legs = ", ".join(sorted(set(per["leg"].astype(str)))) or "none"
        roles = ", ".join(sorted(set(per["role"].astype(str)))) if "role" in per.columns else "unknown"
        for method in REAL_METHODS:
            g = imu[(imu["leg"] == "all") & (imu["method"] == method)]
            if g.empty:
                continue
            r = g.iloc[0]
            rate = f"{float(r['rate_hz']):g} Hz" if "rate_hz" in g.columns else "native rate"
            n_tr = int(r["n_trials"]) if "n_trials" in g.columns else 0
            out["rate"].append({
                "claim": f"  on real IMU crossings: accuracy at {rate}, raw thigh ({method})",
                "paper_value": 100.0 * paper_cfg.rate_accuracy, "project_value": 100.0 * float(r["accuracy"]),
                "project_sd": np.nan, "unit": "% of updates",
                "holds": bool(float(r["accuracy"]) >= paper_cfg.rate_accuracy - 1e-12),
                "detail": f"{n_tr} crossing swings; legs: {legs}; roles: {roles}", "source": AWINDA_SOURCE})
            out["rmse"].append({
                "claim": f"  on real IMU crossings: progress RMSE under real sensor noise ({method})",
                "paper_value": 100.0 * paper_cfg.noise_progress_rmse_max,
                "project_value": 100.0 * float(r["progress_rmse"]), "project_sd": np.nan, "unit": "% of swing",
                "holds": bool(float(r["progress_rmse"]) <= paper_cfg.noise_progress_rmse_max),
                "detail": f"{n_tr} crossing swings at {rate}, no noise added", "source": AWINDA_SOURCE})
    return out


#: the prefix of the real-IMU system's rows (results/awinda/tables/headline.csv) in the main headline
AWINDA_SYSTEM_PREFIX = "  on real IMU crossings, whole system (Awinda laps, held-out subjects): "


def awinda_system_rows(awinda: pd.DataFrame | None, path: str = "awinda/tables/headline.csv") -> list[dict]:
    """The Awinda whole-system headline's rows (``snakemake awinda``), each claim prefixed, for the main table.

    A row keeps the table's own ``baseline_value`` (the mean trajectory's figure beside a network row); a table
    without that column gives a network RMSE row the mean trajectory's RMSE of the same joint (the row
    "... (mean trajectory ...") as its ``baseline_value``, as the synthetic prediction rows carry theirs.
    """
    if awinda is None or not len(awinda):
        return []
    need = {"claim", "paper_value", "project_value", "project_sd", "unit", "holds", "source", "detail"}
    missing = sorted(need - set(awinda.columns))
    if missing:
        raise DataError(f"{path}: column(s) {missing} missing (expected the Awinda system's headline table)")
    claims = awinda["claim"].astype(str)
    rows = []
    for _, r in awinda.iterrows():
        row = {c: r[c] for c in need}
        row["holds"] = None if pd.isna(r["holds"]) else bool(r["holds"] in (True, "True", "true"))
        row["unit"] = "" if pd.isna(r["unit"]) else r["unit"]  # a unitless row (Pearson r) reads back as NaN
        claim = str(r["claim"])
        if "baseline_value" in awinda.columns and not pd.isna(r["baseline_value"]):
            row["baseline_value"] = float(r["baseline_value"])
        elif claim.endswith("normalised RMSE (network)"):
            joint = claim.split(" ", 1)[0]
            mean = awinda.loc[claims.str.startswith(f"{joint} normalised RMSE (mean trajectory"), "project_value"]
            row["baseline_value"] = float(mean.iloc[0]) if len(mean) else np.nan
        row["claim"] = AWINDA_SYSTEM_PREFIX + claim
        rows.append(row)
    return rows


def trial_status(trials: pd.DataFrame, path: str = "trials.csv") -> tuple[str, list[str]]:
    """The run's data source and the ids of the trials it skipped (``status`` other than ``ok``)."""
    for col in ("trial_id", "source", "status"):
        if col not in trials.columns:
            raise DataError(f"{path}: column '{col}' missing (expected the angles stage's trials table)")
    sources = sorted(set(trials["source"].astype(str)))
    skipped = [f"{t} ({s})" for t, s in zip(trials["trial_id"], trials["status"].astype(str)) if s != "ok"]
    return "+".join(sources) if sources else "unknown", skipped


def headline_table(angle_acc: pd.DataFrame, rate_acc: pd.DataFrame, sweep: pd.DataFrame,
                   trials: pd.DataFrame, *, paper_cfg, rate_cfg, noise_cfg, real: pd.DataFrame | None = None,
                   real_imu: pd.DataFrame | None = None, awinda: pd.DataFrame | None = None) -> pd.DataFrame:
    """All headline rows, each with the data source, then a closing row on the trials used and skipped.

    ``paper_cfg`` gives the claims; of ``rate_cfg`` and ``noise_cfg`` only ``tolerance`` is read. ``real`` /
    ``real_imu`` (the real-crossing tables, when built) add the rows of :func:`real_claims` right after the
    phase claim each tests. ``awinda`` (the real-IMU system's held-out headline, when built) adds its rows
    (:func:`awinda_system_rows`) before the closing row.
    """
    source, skipped = trial_status(trials)
    on_real = real_claims(real, paper_cfg, real_imu)
    no_effect, within = noise_claims(sweep, noise_cfg, paper_cfg)
    rows = [*angle_claims(angle_acc, paper_cfg), rate_claim(rate_acc, rate_cfg, paper_cfg), *on_real["rate"],
            no_effect, *on_real["no_effect"], within, *on_real["rmse"]]
    # the reproduction rows above are the paper's estimator; the tracker gets the same claims beside
    if (rate_acc["method"] == "tracker").any() and (sweep["method"] == "tracker").any():
        extra = [rate_claim(rate_acc, rate_cfg, paper_cfg, "tracker"),
                 *noise_claims(sweep, noise_cfg, paper_cfg, "tracker")]
        for r in extra:
            r["claim"] = f"{r['claim']} [tracker, phase.method=tracker]"
        rows += extra
    rows += awinda_system_rows(awinda)
    n_ok = int((trials["status"].astype(str) == "ok").sum())
    rows.append({"claim": "trials used (skipped listed in detail)", "paper_value": np.nan,
                 "project_value": float(n_ok), "project_sd": np.nan, "unit": "trials", "holds": None,
                 "detail": "skipped: " + ("; ".join(skipped) if skipped else "none")})
    for r in rows:
        r.setdefault("source", source)
    return pd.DataFrame(rows, columns=COLUMNS)
