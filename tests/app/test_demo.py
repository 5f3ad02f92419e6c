"""hdtorque.app.demo: the library runs the demo and writes its report, table and figures."""

import json

import pytest

from hdtorque.analysis.comparison import compare_runs
from hdtorque.app.demo import DEMO_SCENARIOS, run_demo
from hdtorque.config import load_config


@pytest.mark.slow
def test_run_demo_writes_report_json_and_figures_from_its_runs(tmp_path):
    cfg = load_config(overrides=["scenario.revolutions=6", "scenario.max_revolutions=6"])
    seen = []
    res = run_demo(cfg, tmp_path / "demo", controllers=["dob-rlc"],
                   progress=lambda s, n, run: seen.append((s, n)))
    assert seen == [(s, n) for s in DEMO_SCENARIOS for n in ("imc", "dob-rlc")]
    data = json.loads(res.json.read_text())
    for s in DEMO_SCENARIOS:
        assert data[s] == [r.to_dict() for r in compare_runs(s, res.runs[s])]
        assert res.runs[s]["dob-rlc"].config.scenario.name == s
    text = res.report.read_text()
    assert "## quasi-constant (6 revolutions" in text and "## variable-speed" in text
    assert len(res.figures) == 5 and all(f.exists() for f in res.figures)
    assert all(f"]({f.name})" in text for f in res.figures)
