"""Studies store the validity of every run (issue 14 item 4): ``valid``, ``n_validity``,
``validity_kinds`` (';'-joined) and ``stopped`` in table.csv / table.parquet and the run json; the
seismic traffic study carries them into its table and report.md marks invalid runs.

The invalid run is real: the default viaduct (``vbi_exudyn.defaults.default_viaduct``, 0.6 m seats)
under the built-in record scaled x100, which drives a bearing past its seat (the run stops,
``meta["stopped"] == "unseated"``); the same grid at x1 is valid.
"""
import json
import textwrap

import numpy as np
import pandas as pd
import pytest

import vbi_exudyn as vx
from vbi_exudyn.records import default_record
from vbi_exudyn.study import load_study, run_grid
from vbi_exudyn.study.metrics import VALIDITY_COLUMNS, validity_columns
from vbi_exudyn.seismic_traffic import comparison, report

STUDY = textwrap.dedent('''
    import vbi_exudyn as vx
    from vbi_exudyn.defaults import default_viaduct
    from vbi_exudyn.errors import allow_implausible
    from vbi_exudyn.records import default_record
    from vbi_exudyn.study import bridge_metrics

    PARAMETERS = {"scale": 1.0}
    GRID = {"scale": [1.0, 100.0]}
    IM = "scale"

    def build_run(*, scale):
        with allow_implausible():  # PGA 10 g at x100: refused as implausible input unless asked for
            gm = default_record("horizontal").trimmed(0.0, 1.5).scaled(scale)
            return vx.Scenario(deck=default_viaduct(elements_per_span=4), duration=1.0, dt=5e-3,
                               excitation=vx.Excitation.uniform(longitudinal=gm), name="pga_scale")

    def summarize(results, params):
        return bridge_metrics(results, params, pier_height=10.0)
''')


def test_a_two_run_grid_stores_validity_in_table_and_run_json(tmp_path):
    script = tmp_path / "pga_study.py"
    script.write_text(STUDY)
    st = load_study(script)
    out = tmp_path / "st"
    df = run_grid(list(st.runs), st.build, st.summarize, out, workers=2, progress=False)
    assert list(df["status"]) == ["ok", "ok"], df["error"].tolist()
    ok, bad = df.iloc[0], df.iloc[1]
    assert ok["valid"] is True or ok["valid"] == True  # noqa: E712 (numpy bool)
    assert ok["n_validity"] == 0 and ok["validity_kinds"] == "" and ok["stopped"] == ""
    assert not bad["valid"] and bad["n_validity"] >= 1 and bad["stopped"] == "unseated"
    assert "unseated" in bad["validity_kinds"].split(";")
    # the columns come right before status, in both files
    cols = list(df.columns)
    assert cols[cols.index("status") - 4: cols.index("status")] == list(VALIDITY_COLUMNS)
    for table in (pd.read_csv(out / "table.csv", keep_default_na=False), pd.read_parquet(out / "table.parquet")):
        assert [str(v).lower() for v in table["valid"]] == ["true", "false"]
        assert list(table["stopped"]) == ["", "unseated"]
        assert str(table["validity_kinds"][1]) == bad["validity_kinds"]
    recs = [json.loads(p.read_text()) for p in sorted((out / "runs").glob("*.json"))]
    by_scale = {r["params"]["scale"]: r for r in recs}
    assert by_scale[100.0]["valid"] is False and by_scale[100.0]["stopped"] == "unseated"
    assert by_scale[100.0]["n_validity"] == bad["n_validity"]
    assert by_scale[1.0]["valid"] is True and by_scale[1.0]["validity_kinds"] == ""


def _unseat(seat):
    h = default_record("horizontal").trimmed(0.0, 4.0)
    deck = vx.DeckSpec(spans=(20.0,), EI=1e12, EA=1e12, mass_per_length=5000.0, elements_per_span=4,
                       supports=(vx.elastomeric_bearing(kx=2e5, seat_length=seat, name="A1", rubber_thickness=0.2),
                                 vx.movable_bearing(mu=0.0, name="A2")))
    return vx.Scenario(deck=deck, duration=3.0, dt=2e-3, excitation=vx.Excitation.uniform(longitudinal=h))


def test_validity_columns_of_results():
    good, stopped = vx.simulate(_unseat(5.0)), vx.simulate(_unseat(0.05))
    assert validity_columns(good) == {"valid": True, "n_validity": 0, "validity_kinds": "", "stopped": ""}
    v = validity_columns(stopped)
    assert v["valid"] is False and v["stopped"] == "unseated" and v["validity_kinds"].split(";")[0] == "unseated"
    assert v["n_validity"] == len(stopped.meta["validity"])
    assert validity_columns(good, failed=True)["valid"] is False  # a failed solve is never valid
    # an older result without meta["validity"] is checked on the spot
    old = vx.Results(time=stopped.time, channels=stopped.channels, units=stopped.units,
                     meta={k: v for k, v in stopped.meta.items() if k not in ("validity", "valid")})
    assert validity_columns(old)["validity_kinds"] == v["validity_kinds"]


def test_traffic_study_metrics_and_report_mark_invalid_runs(tmp_path):
    rows = []
    for case, seat in (("bridge_alone", 5.0), ("moving", 0.05)):
        m = comparison.metrics(vx.simulate(_unseat(seat)))
        m.update(record="rec1", case=case, complete=seat > 1.0)
        rows.append(m)
    df = comparison.with_ratios(pd.DataFrame(rows))
    assert list(df["valid"]) == [True, False] and list(df["stopped"]) == ["", "unseated"]
    p = report.write_report(tmp_path, df=df, modal={"bridge": [], "coupled": [], "coupled_bridge_dominated": []},
                            figures=[], notes=[], settings={"runs": 2})
    txt = p.read_text()
    assert "## Validity" in txt and "**1 of 2 runs are INVALID**" in txt
    assert "* rec1/moving: unseated; run stopped: unseated" in txt
    peak_rows = [ln for ln in txt.splitlines() if ln.startswith("| rec1 |")]
    assert any("| moving | **INVALID** | unseated | unseated |" in ln for ln in peak_rows), peak_rows
    assert any("| bridge_alone | yes |" in ln for ln in peak_rows), peak_rows
    # an all-valid table says so
    lines = report.validity_section(df[df["valid"]])
    assert lines[2].startswith("All 1 runs are valid")
