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
#: spatial per-component metrics (issue 16 item 7; absent in planar runs): the transverse plane of each
#: pier (``*_z_<p>``: ``drift_z_`` and ``displacement_ductility_z_`` etc. also match the planar prefixes),
#: bearings in z, the deck's torsion and transverse acceleration; see :func:`spatial_component_metrics`
SPATIAL_METRIC_PREFIXES = ("pier_top_uz_", "pier_top_az_", "bearing_uz_")
SPATIAL_BRIDGE_METRICS = ("deck_torsion_max", "deck_az_max", "deck_uz_rel_max")
#: vehicle safety columns of a spatial run (``safety_*`` of :func:`vbi_exudyn.vehicle_safety.safety_summary`)
SPATIAL_VEHICLE_METRICS = ("safety_max_roll", "safety_max_lateral_slip", "safety_max_wheel_liftoff",
                           "safety_max_line_liftoff", "safety_max_unloading_ratio", "safety_n_overturned",
                           "vehicle_lateral_drift_max")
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


def spatial_component_metrics(res, pier_heights=None) -> dict:
    """The transverse-plane counterparts of :func:`component_metrics` (spatial runs; {} for planar).

    Per pier ``<p>``: ``pier_top_uz_<p>`` = max |``top/uz_rel``| [m], ``pier_top_az_<p>`` = max
    |``top/az``| [m/s²]; from ``meta["piers"][p]["transverse"]`` (piers with a capacity)
    ``drift_z_<p>``, ``displacement_ductility_z_<p>``, ``residual_drift_z_<p>``; from
    ``meta["hinges"][p]["transverse"]`` ``ductility_z_<p>`` and ``residual_rotation_z_<p>``;
    ``base_shear_z_<p>`` = max |``hinge_transverse/moment``| / H (the same estimate as the
    longitudinal one). Per bearing ``<b>``: ``bearing_uz_<b>`` = max |``uz_rel``| [m],
    ``bearing_force_z_<b>`` = max |``shear_force_z``| [N]; per support line of two bearings the
    planar names ``bearing_ux_<line>`` (larger of the two), ``bearing_force_<line>`` (max |F_L + F_R|)
    and ``bearing_energy_<line>`` (sum); the z values are each left out below :data:`HELD_ROUNDOFF`
    (a bearing held in z moves by round-off; the guided friction bearings' ``shear_force_z``
    channel reads ~1e-7 N although the guide holds them, measured: their transverse reaction is not
    in that channel, so only the fixed line's z force is reported)."""
    m = {}
    heights = _heights(res, pier_heights)
    pc = res.meta.get("piers", {}) or {}
    hg = res.meta.get("hinges", {}) or {}
    for p in sorted({n.split("/")[1] for n in res.names("pier/*/top/uz_rel")}):
        m[f"pier_top_uz_{p}"] = float(np.max(np.abs(res[f"pier/{p}/top/uz_rel"])))
        if f"pier/{p}/top/az" in res:
            m[f"pier_top_az_{p}"] = float(np.max(np.abs(res[f"pier/{p}/top/az"])))
        tr = (pc.get(p) or {}).get("transverse")
        if tr:
            m[f"drift_z_{p}"] = float(tr["drift_max"])
            m[f"displacement_ductility_z_{p}"] = float(tr["displacement_ductility"])
            m[f"residual_drift_z_{p}"] = abs(float(tr["residual_drift"]))
        ht = (hg.get(p) or {}).get("transverse")
        if ht:
            m[f"ductility_z_{p}"] = float(ht["ductility"])
            rr, ty = abs(float(ht["residual_rotation"])), ht.get("yield_rotation")
            m[f"residual_rotation_z_{p}"] = 0.0 if ty and rr <= ENERGY_ROUNDOFF * float(ty) else rr
        H = heights.get(p)
        if H and f"pier/{p}/hinge_transverse/moment" in res:
            m[f"base_shear_z_{p}"] = float(np.max(np.abs(res[f"pier/{p}/hinge_transverse/moment"]))) / H
    for b in sorted({n.split("/")[1] for n in res.names("bearing/*/uz_rel")}):
        # a bearing held in z moves by round-off (~1e-16 m): left out, its ratios would be noise
        u = float(np.max(np.abs(res[f"bearing/{b}/uz_rel"])))
        if u > HELD_ROUNDOFF[0]:
            m[f"bearing_uz_{b}"] = u
        if f"bearing/{b}/shear_force_z" in res:
            f = float(np.max(np.abs(res[f"bearing/{b}/shear_force_z"])))
            if f > HELD_ROUNDOFF[1]:
                m[f"bearing_force_z_{b}"] = f
    # support lines of two bearings (<line>L / <line>R): the line's x values under the planar names
    # (bearing_ux_<line> = the larger of the two, bearing_force_<line> = max |F_L + F_R|, energy = sum),
    # so the planar and spatial tables compare line by line
    names = {n.split("/")[1] for n in res.names("bearing/*/ux_rel")}
    for line in sorted({b[:-1] for b in names if b[-1] in "LR" and {b[:-1] + "L", b[:-1] + "R"} <= names}):
        L, R = f"bearing/{line}L", f"bearing/{line}R"
        u = float(max(np.max(np.abs(res[L + "/ux_rel"])), np.max(np.abs(res[R + "/ux_rel"]))))
        m[f"bearing_ux_{line}"] = u
        f = np.inf
        if f"{L}/shear_force" in res and f"{R}/shear_force" in res:
            f = m[f"bearing_force_{line}"] = float(np.max(np.abs(res[f"{L}/shear_force"] + res[f"{R}/shear_force"])))
        es = [res[f"{x}/dissipated_energy"] for x in (L, R) if f"{x}/dissipated_energy" in res]
        if len(es) == 2 and len(es[0]) and len(es[1]):
            e = float(es[0][-1] + es[1][-1])
            m[f"bearing_energy_{line}"] = 0.0 if abs(e) <= ENERGY_ROUNDOFF * u * f else e
    if res.names("deck/*/torsion"):
        m["deck_torsion_max"] = _absmax(res, "deck/*/torsion")
        m["deck_az_max"] = _absmax(res, "deck/*/az")
        m["deck_uz_rel_max"] = _absmax(res, "deck/*/uz_rel")
    return m


def lateral_drift(res) -> float:
    """Largest lateral drift of a vehicle in its lane [m]: max over vehicles and time of
    |``vehicle/<v>/body/uz_rel``(t) - its value at t = 0| (the body's centre of mass relative to the
    road under its wheels: tyre deflection, tyre sliding and the roll sway at the CoG height);
    NaN without such channels (planar). The tyre-level sliding alone is ``safety_max_lateral_slip``.
    Compare with the lane margin (lane width - vehicle width) / 2 (0.5 m for a 2.5 m truck in a
    3.5 m lane)."""
    names = res.names("vehicle/*/body/uz_rel")
    if not names:
        return float("nan")
    return float(max(np.max(np.abs(res[n] - res[n][0])) for n in names))


#: below these a transverse bearing displacement [m] / force [N] is round-off of a held bearing (left out)
HELD_ROUNDOFF = (1e-9, 1.0)


def ratio_metrics(columns) -> list:
    """The metric columns that get a ratio to the bridge alone: :data:`BRIDGE_METRICS`, then the
    per-component ones of :func:`component_metrics` present in ``columns`` (sorted)."""
    cols = [c for c in columns if isinstance(c, str) and not c.endswith("/alone")]
    comp = sorted(c for c in cols if c not in BRIDGE_METRICS
                  and c.startswith(PIER_METRIC_PREFIXES + BEARING_METRIC_PREFIXES + SPATIAL_METRIC_PREFIXES)
                  and not c.startswith("bearing_ux_rel") and not c.endswith("_max"))
    return [k for k in BRIDGE_METRICS + SPATIAL_BRIDGE_METRICS if k in cols] + comp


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
    m.update(spatial_component_metrics(res))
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
        if res.names("vehicle/*/body/uz_rel"):
            m["vehicle_lateral_drift_max"] = lateral_drift(res)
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
