"""``hdtorque export c|fmu``: files written; bad requests are one line and exit code 2."""

from __future__ import annotations

import pytest

from hdtorque.cli import main


def test_export_c_writes_the_library(tmp_path, capsys):
    assert main(["export", "c", "--out", str(tmp_path / "c"), "-c", "dob-rlc-memory",
                 "--set", "controller.memory_cells=64"]) == 0
    names = sorted(p.name for p in (tmp_path / "c").iterdir())
    assert names == ["CMakeLists.txt", "Makefile", "README.md", "example_main.c",
                     "hdtorque_controller.c", "hdtorque_controller.h", "hdtorque_params.c"]
    assert "#define HDT_NGRID 64" in (tmp_path / "c" / "hdtorque_controller.h").read_text()
    assert "memory_cells = 64" in (tmp_path / "c" / "hdtorque_params.c").read_text()
    assert "wrote 7 files" in capsys.readouterr().out


@pytest.mark.parametrize("args", [
    ["export", "c", "--out", "{tmp}/c", "-c", "no-such-controller"],
    ["export", "c", "--out", "{tmp}/a-file/sub", "-c", "imc"],
    ["export", "c", "--out", "{tmp}/c", "--precision", "half"],
    ["export", "fmu", "--out", "{tmp}/a-file/x.fmu", "-c", "imc"],
])
def test_bad_export_is_one_line_exit_2(args, tmp_path, capsys):
    (tmp_path / "a-file").write_text("")
    assert main([a.format(tmp=tmp_path) for a in args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hdtorque: error: ") and err.count("\n") == 1, err


def test_export_fmu_without_a_compiler_is_one_line_exit_2(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path))  # no compiler there
    assert main(["export", "fmu", "--out", str(tmp_path / "c.fmu"), "-c", "imc"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "C compiler" in err, err
    assert not (tmp_path / "c.fmu").exists()
