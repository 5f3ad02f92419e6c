"""CLI edge cases: unreadable config, --out a file, an oversized speed grid."""

from hdtorque.cli import main


def test_cli_edge_cases(tmp_path, capsys):
    assert main(["simulate", "quasi-constant", "--config", str(tmp_path)]) == 2
    assert "cannot be read" in capsys.readouterr().err
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["simulate", "quasi-constant", "--out", str(f),
                 "--set", "scenario.revolutions=1"]) == 2
    assert "--out must be a folder" in capsys.readouterr().err
    assert main(["stability", "--speed-rps", "1:1e9:1e-9", "--json"]) == 2
    err = capsys.readouterr().err
    assert "more than" in err and len(err.strip().splitlines()) == 1
