"""Peak response metrics of one run and ratios to the bridge-alone case."""
from __future__ import annotations

import numpy as np

#: bridge metrics that get a ratio to the bridge-alone case
BRIDGE_METRICS = ("pier_top_ux_rel_max", "pier_top_ax_max", "hinge_rotation_max", "ductility_max",
                  "residual_rotation_max", "bearing_ux_rel_max", "deck_ax_max", "deck_ay_max",
                  "displacement_ductility_max", "drift_max")
#: per-component metrics (issue 16, item 4): ``<prefix><pier>`` / ``<prefix><bearing>``; see :func:`component_metrics`
PIER_METRIC_PREFIXES = ("pier_top_ux_", "pier_top_ax_", "drift_", "displacement_ductility_", "residual_drift_",
                        "base_shear_", "ductility_", "residual_rotation_")
BEARING_METRIC_PREFIXES = ("bearing_ux_", "bearing_force_", "bearing_energy_")
#: |bearing energy| <= this × max|force| × max|displacement| is round-off of an elastic bearing: 0
ENERGY_ROUNDOFF = 1e-9
VEHICLE_METRICS = ("vehicle_ay_max", "vehicle_ax_max", "min_wheel_load_ratio", "lift_off_time_max", "n_vehicles",
                   "safety_max_unloading_ratio", "safety_max_line_liftoff", "comfort_a_v_max")


def _absmax(res, pattern):
    names = res.names(pattern)
    return float(max((np.max(np.abs(res[n])) for n in names), default=np.nan))


def _heights(res, pier_heights=None) -> dict:
    if pier_heights is not None:
        return {k: float(v) for k, v in pier_heights.items()}
    return dict(((res.meta.get("model_limits") or {}).get("pier_heights")) or {})


def component_metrics(res, pier_heights=None) -> dict:
    """Peak metrics of each pier and bearing separately (issue 16, item 4), SI units.

    Per pier ``<p>`` (channels ``pier/<p>/...``):

    * ``pier_top_ux_<p>`` = max |``top/ux_rel``| [m] (pier top relative to its own base);
    * ``pier_top_ax_<p>`` = max |``top/ax``| [m/s²] (absolute acceleration);
    * ``drift_<p>`` = max |ux_rel| / H [-] (``meta["piers"]`` when the pier has a capacity, else
      from the pier height);
    * ``displacement_ductility_<p>`` = drift_max / drift_yield and ``residual_drift_<p>`` = |drift
      left by the committed plastic rotation| (only for piers with a capacity, ``meta["piers"]``);
    * ``ductility_<p>`` = the base hinge's rotation ductility max |theta| / theta_y and
      ``residual_rotation_<p>`` = |committed plastic rotation at the end| [rad] (``meta["hinges"]``;
      below :data:`ENERGY_ROUNDOFF` × theta_y it is round-off of an elastic run and given as 0);
    * ``base_shear_<p>`` = max |``hinge/moment``| / H [N]: an **estimate** of the base shear of a
      cantilever pier loaded at its top (V = M_base / H, Priestley, Calvi & Kowalsky 2007, sect.
      4.2); it leaves out the pier's own distributed inertia (its moment arm is ~H/2, not H) and any
      moment at the top, so it is the shear carried from the superstructure, not the total.

    Per bearing ``<b>`` (channels ``bearing/<b>/...``): ``bearing_ux_<b>`` = max |``ux_rel``| [m],
    ``bearing_force_<b>`` = max |``shear_force``| [N], ``bearing_energy_<b>`` = ``dissipated_energy``
    at the end of the run [J], 0 when it is below :data:`ENERGY_ROUNDOFF` × max|force| × max|u| (the
    round-off of an elastic bearing's work minus its stored energy, ~1e-14 J, whose ratios would be
    noise); a channel a run does not have is left out of the dict.

    Parameters
    ----------
    res : Results
    pier_heights : dict, optional
        {pier: H [m]}; default ``res.meta["model_limits"]["pier_heights"]`` (written by every
        2D run). Without a height, drift and base shear are left out.
    """
    m = {}
    heights = _heights(res, pier_heights)
    pc = res.meta.get("piers", {}) or {}
    for p in sorted({n.split("/")[1] for n in res.names("pier/*/top/ux_rel")}):
        u = float(np.max(np.abs(res[f"pier/{p}/top/ux_rel"])))
        m[f"pier_top_ux_{p}"] = u
        if f"pier/{p}/top/ax" in res:
            m[f"pier_top_ax_{p}"] = float(np.max(np.abs(res[f"pier/{p}/top/ax"])))
        H = heights.get(p)
        if p in pc:
            m[f"drift_{p}"] = float(pc[p]["drift_max"])
            m[f"displacement_ductility_{p}"] = float(pc[p]["displacement_ductility"])
            m[f"residual_drift_{p}"] = abs(float(pc[p]["residual_drift"]))
        elif H:
            m[f"drift_{p}"] = u / H
        hg = (res.meta.get("hinges") or {}).get(p)
        if hg:
            m[f"ductility_{p}"] = float(hg["ductility"])
            rr, ty = abs(float(hg["residual_rotation"])), hg.get("yield_rotation")
            m[f"residual_rotation_{p}"] = 0.0 if ty and rr <= ENERGY_ROUNDOFF * float(ty) else rr
        if H and f"pier/{p}/hinge/moment" in res:
            m[f"base_shear_{p}"] = float(np.max(np.abs(res[f"pier/{p}/hinge/moment"]))) / H
    for b in sorted({n.split("/")[1] for n in res.names("bearing/*/ux_rel")}):
        m[f"bearing_ux_{b}"] = float(np.max(np.abs(res[f"bearing/{b}/ux_rel"])))
        if f"bearing/{b}/shear_force" in res:
            m[f"bearing_force_{b}"] = float(np.max(np.abs(res[f"bearing/{b}/shear_force"])))
        if f"bearing/{b}/dissipated_energy" in res and len(res[f"bearing/{b}/dissipated_energy"]):
            e = float(res[f"bearing/{b}/dissipated_energy"][-1])
            fu = m[f"bearing_ux_{b}"] * m.get(f"bearing_force_{b}", np.inf)
            # an elastic bearing's "dissipated" energy is round-off (work minus stored energy, ~1e-14 J)
            m[f"bearing_energy_{b}"] = 0.0 if abs(e) <= ENERGY_ROUNDOFF * fu else e
    return m


def ratio_metrics(columns) -> list:
    """The metric columns that get a ratio to the bridge alone: :data:`BRIDGE_METRICS`, then the
    per-component ones of :func:`component_metrics` present in ``columns`` (sorted)."""
    cols = [c for c in columns if isinstance(c, str) and not c.endswith("/alone")]
    comp = sorted(c for c in cols if c not in BRIDGE_METRICS
                  and c.startswith(PIER_METRIC_PREFIXES + BEARING_METRIC_PREFIXES)
                  and not c.startswith("bearing_ux_rel") and not c.endswith("_max"))
    return [k for k in BRIDGE_METRICS if k in cols] + comp


def metrics(res, *, failed: bool = False) -> dict:
    """Flat dict of the study's peak metrics of one :class:`Results` (SI units): the aggregated
    maxima over piers/bearings (``*_max``), the per-component ones (:func:`component_metrics`) and
    the run's validity columns (``valid``, ``n_validity``, ``validity_kinds``, ``stopped``: see
    :func:`vbi_exudyn.study.metrics.validity_columns`; ``failed``: partial results of a failed run)."""
    from ..study.metrics import validity_columns

    m = dict(validity_columns(res, failed=failed))
    for p in sorted({n.split("/")[1] for n in res.names("pier/*/top/ux_rel")}):
        m[f"{p}_top_ux_rel"] = float(np.max(np.abs(res[f"pier/{p}/top/ux_rel"])))
        m[f"{p}_top_ax"] = float(np.max(np.abs(res[f"pier/{p}/top/ax"])))
        m[f"{p}_hinge_rotation"] = float(np.max(np.abs(res[f"pier/{p}/hinge/rotation"])))
    for b in sorted({n.split("/")[1] for n in res.names("bearing/*/ux_rel")}):
        m[f"bearing_{b}_ux_rel"] = float(np.max(np.abs(res[f"bearing/{b}/ux_rel"])))
    m["pier_top_ux_rel_max"] = _absmax(res, "pier/*/top/ux_rel")
    m["pier_top_ax_max"] = _absmax(res, "pier/*/top/ax")
    m["hinge_rotation_max"] = _absmax(res, "pier/*/hinge/rotation")
    h = res.meta.get("hinges", {})
    m["ductility_max"] = float(max((v["ductility"] for v in h.values()), default=np.nan))
    # residual_rotation is the committed plastic rotation at the end of the run (issue 14)
    m["residual_rotation_max"] = float(max((abs(v["residual_rotation"]) for v in h.values()), default=np.nan))
    # piers with capacities (meta["piers"]): drift and displacement ductility of the pier top
    pc = res.meta.get("piers", {}) or {}
    m["drift_max"] = float(max((v["drift_max"] for v in pc.values()), default=np.nan))
    m["displacement_ductility_max"] = float(max((v["displacement_ductility"] for v in pc.values()), default=np.nan))
    m["residual_drift_max"] = float(max((abs(v["residual_drift"]) for v in pc.values()), default=np.nan))
    m["hinge_energy_total"] = float(sum(v["dissipated_energy"] for v in h.values()))
    m["bearing_ux_rel_max"] = _absmax(res, "bearing/*/ux_rel")
    m["deck_ax_max"] = _absmax(res, "deck/*/ax")
    m["deck_ay_max"] = _absmax(res, "deck/*/ay")
    m.update(component_metrics(res))
    m["unseated"] = ",".join(res.meta.get("unseated_bearings", []))
    veh = sorted({n.split("/")[1] for n in res.names("vehicle/*/body/ay")})
    m["n_vehicles"] = len(veh)
    if veh:
        m["vehicle_ay_max"] = _absmax(res, "vehicle/*/body/ay")
        m["vehicle_ax_max"] = _absmax(res, "vehicle/*/body/ax")
        ratios, lift = [], []
        dt = float(np.median(np.diff(res.time))) if len(res.time) > 1 else 0.0
        for n in res.names("vehicle/*/axle*/contact_force"):
            f = res[n]
            f0 = f[0] if f[0] > 0 else np.max(f)
            ratios.append(float(np.min(f) / f0) if f0 > 0 else np.nan)
            lift.append(float(np.sum(res[n.replace("contact_force", "lift_off")] > 0.5) * dt))
        m["min_wheel_load_ratio"] = float(np.nanmin(ratios))
        m["lift_off_time_max"] = float(max(lift))
        m["lift_off_axles"] = int(sum(1 for x in lift if x > 0))
        from ..comfort import comfort
        from ..vehicle_safety import safety_summary, vehicle_safety

        m.update({f"safety_{k}": v for k, v in safety_summary(vehicle_safety(res)).items()})
        # ISO 2631-1 point vibration total value of the body centre (seat transfer not modelled)
        m["comfort_a_v_max"] = float(max(comfort(res, vehicle=v).a_v for v in veh)) if res.time[-1] > 1.0 else np.nan
    else:
        for k in ("vehicle_ay_max", "vehicle_ax_max", "min_wheel_load_ratio", "lift_off_time_max",
                  "safety_max_unloading_ratio", "safety_max_line_liftoff", "comfort_a_v_max"):
            m[k] = np.nan
        m["lift_off_axles"] = 0
    return m


def with_ratios(df):
    """Add ``<metric>/alone`` columns: each bridge metric (:func:`ratio_metrics`: the aggregated and the
    per-component ones) over the bridge-alone value of the same record (and the same ``traffic_seed``
    when the bridge-alone case was run once per seed; else the record's single bridge-alone run)."""

    df = df.copy()
    alone = df[df["case"] == "bridge_alone"]
    by_seed = "traffic_seed" in df and alone["record"].duplicated().any()
    if alone["record"].duplicated().any() and not by_seed:
        from ..errors import SpecError

        raise SpecError("table", "several bridge_alone runs of one record",
                        "give a 'traffic_seed' column to pair them, or keep one bridge_alone run per record")
    if by_seed:
        key = list(zip(df["record"], df["traffic_seed"]))
        alone = alone.set_index(["record", "traffic_seed"])
    else:
        key = df["record"]
        alone = alone.set_index("record")
    for k in ratio_metrics(df.columns):
        if k in df:
            ref = np.array([alone[k].get(r, np.nan) for r in key], dtype=float) if k in alone else np.nan
            df[f"{k}/alone"] = df[k] / ref
    return df


def ratio_summary(df):
    """Mean, min and max over records of every ratio column, per case."""
    cols = [c for c in df.columns if c.endswith("/alone")]
    return df.groupby("case")[cols].agg(["mean", "min", "max"])
