"""Learned-state files: format, fingerprint, checks, atomic writes (issue 12, item 5)."""

import os
import random
import signal
import time
import zipfile

import numpy as np
import pytest

from hdtorque.controllers import layout, learned_state
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.layout import N_FIXED_STATES as WEIGHTS
from hdtorque.controllers.layout import S_NUPD
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import DataError, ParameterError

KINDS = ("imc", "dob-rlc", "dob-rlc-memory", "rlc-error", "dob-feedback", "dob-afc",
         "dob-rlc-pc")


@pytest.fixture(scope="module")
def designs():
    return {k: design_controller(ControllerSettings(name=k)) for k in KINDS}


def _learned(design, value=1.5, n=7):
    """A controller holding a recognisable state within its bounds."""
    ctrl = design.controller()
    s = ctrl.learned_state()
    s[S_NUPD] = n
    if design.orders:
        s[WEIGHTS] = value
        s[WEIGHTS + 1] = -value / 2
    if design.name in ("dob-rlc-memory", "rlc-error"):
        off = int(layout.off_table.py_func(ctrl.program.ints))
        s[off: off + 5] = value
    ctrl.load_state(s)
    return ctrl


@pytest.mark.parametrize("kind", KINDS)
def test_round_trip_every_kind(designs, kind, tmp_path):
    ctrl = _learned(designs[kind])
    written = ctrl.save(tmp_path / "s.npz")
    other = designs[kind].controller()
    other.load(written)
    assert np.array_equal(other.learned_state(), ctrl.learned_state())
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


def test_save_and_load_use_the_same_path(designs, tmp_path):
    ctrl = _learned(designs["dob-rlc"])
    assert ctrl.save(tmp_path / "x") == tmp_path / "x.npz"
    other = designs["dob-rlc"].controller()
    other.load(tmp_path / "x")
    assert np.array_equal(other.learned_state(), ctrl.learned_state())
    other.load(tmp_path / "x.npz")  # both spellings name one file
    assert sorted(os.listdir(tmp_path)) == ["x.npz"]


def test_a_folder_is_refused(designs, tmp_path):
    ctrl = _learned(designs["dob-rlc"])
    folder = tmp_path / "d"
    folder.mkdir()
    with pytest.raises(ParameterError, match="folder"):
        ctrl.save(folder)
    with pytest.raises(ParameterError, match="folder"):
        ctrl.save(str(tmp_path / "e") + os.sep)
    assert sorted(os.listdir(tmp_path)) == ["d"]  # no d.npz beside it
    with pytest.raises(DataError, match="folder"):
        ctrl.load(folder)


def _assert_refused(ctrl, path, *fragments):
    before = ctrl.learned_state()
    with pytest.raises(DataError) as info:
        ctrl.load(path)
    msg = str(info.value)
    assert str(path) in msg or str(path) + ".npz" in msg, msg
    assert "\n" not in msg
    for f in fragments:
        assert f in msg, msg
    assert np.array_equal(ctrl.learned_state(), before)  # unchanged after a failed load


@pytest.fixture
def target(designs):
    return _learned(designs["dob-rlc"], value=0.25, n=3)


def test_truncated_and_zero_byte_files(designs, target, tmp_path):
    good = _learned(designs["dob-rlc"]).save(tmp_path / "good.npz")
    data = good.read_bytes()
    for cut in (len(data) // 2, 30, len(data) - 10):
        (tmp_path / "cut.npz").write_bytes(data[:cut])
        _assert_refused(target, tmp_path / "cut.npz", "cannot read")
    (tmp_path / "zero.npz").write_bytes(b"")
    _assert_refused(target, tmp_path / "zero.npz", "cannot read")
    (tmp_path / "junk.npz").write_text("no")
    _assert_refused(target, tmp_path / "junk.npz", "cannot read")
    _assert_refused(target, tmp_path / "missing.npz", "no such")


def test_npy_file(target, tmp_path):
    np.save(tmp_path / "a.npy", target.learned_state())
    _assert_refused(target, tmp_path / "a.npy", "no such", "append .npz")
    os.replace(tmp_path / "a.npy", tmp_path / "b.npz")
    _assert_refused(target, tmp_path / "b.npz", "not an .npz")


def _rewrite(path, **changes):
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    data.update(changes)
    for k, v in list(data.items()):
        if v is None:
            del data[k]
    np.savez(path, **data)


def test_weight_beyond_the_bound(designs, tmp_path):
    """A 300 Nm weight must not enter a 40 Nm-bounded controller."""
    wide = design_controller(ControllerSettings(name="dob-rlc", max_feedforward_nm=400.0))
    ctrl = _learned(designs["dob-rlc"])
    p = ctrl.save(tmp_path / "w.npz")
    with np.load(p) as f:
        state = f["state"].copy()
    state[WEIGHTS] = 300.0
    _rewrite(p, state=state, bound=np.float64(40.0))
    target = _learned(designs["dob-rlc"], value=0.25)
    assert target.program.floats[2] == 40.0
    _assert_refused(target, p, "bound 40 Nm", "300", "weights")
    # the same state is fine for a controller bounded at 400 Nm, with a file saying so
    _rewrite(p, bound=np.float64(400.0))
    w = wide.controller()
    w.load(p)
    assert w.learned_state()[WEIGHTS] == 300.0


@pytest.mark.parametrize("block", ["table", "table_other", "table_steady"])
def test_table_cell_beyond_the_bound(designs, tmp_path, block):
    """Both directions' tables (and the kept steady one) are bounded."""
    ctrl = _learned(designs["dob-rlc-memory"])
    p = ctrl.save(tmp_path / "t.npz")
    with np.load(p) as f:
        state = f["state"].copy()
    state[int(getattr(layout, f"off_{block}").py_func(ctrl.program.ints)) + 3] = -300.0
    _rewrite(p, state=state)
    _assert_refused(_learned(designs["dob-rlc-memory"], 0.1), p, f"({block.replace('_', ' ')})",
                    "bound")


def test_table_direction_out_of_range(designs, tmp_path):
    ctrl = _learned(designs["dob-rlc-memory"])
    p = ctrl.save(tmp_path / "d.npz")
    with np.load(p) as f:
        state = f["state"].copy()
    state[layout.S_TABLE_DIR] = 3.0
    _rewrite(p, state=state)
    _assert_refused(_learned(designs["dob-rlc-memory"], 0.1), p, "table_dir", "-2, -1, 0, 1")


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_weights(designs, target, tmp_path, bad):
    p = _learned(designs["dob-rlc"]).save(tmp_path / "n.npz")
    with np.load(p) as f:
        state = f["state"].copy()
    state[WEIGHTS + 1] = bad
    _rewrite(p, state=state)
    _assert_refused(target, p, "finite", "weights")


def test_q_do_of_another_design(tmp_path):
    """A state learned behind a 50 Hz Q_do is refused by a 180 Hz design, naming both."""
    slow = design_controller(ControllerSettings(name="dob-rlc", q_do_cutoff_hz=50.0))
    p = _learned(slow).save(tmp_path / "q.npz")
    target = _learned(design_controller(ControllerSettings(name="dob-rlc")), 0.3)
    with pytest.raises(DataError) as info:
        target.load(p)
    msg = str(info.value)
    assert "q_do" in msg
    lo, hi = [float(w) for w in msg.replace("Hz", " ").split() if _isfloat(w)][-2:]
    assert abs(lo - 50) < 5 and abs(hi - 180) < 15, msg


def _isfloat(w):
    try:
        float(w)
    except ValueError:
        return False
    return True


@pytest.mark.parametrize(("field", "settings"), [
    ("kind", {"name": "dob-afc"}),
    ("dt", {"dt": 2e-4}),
    ("orders", {"orders": (4.0,)}),
    ("bound", {"max_feedforward_nm": 30.0}),
])
def test_every_fingerprint_field(designs, tmp_path, field, settings):
    p = _learned(designs["dob-rlc"]).save(tmp_path / "f.npz")
    other = design_controller(ControllerSettings(**{"name": "dob-rlc", **settings}))
    _assert_refused(other.controller(), p, f": {field}:")


def test_table_cells_and_gains(designs, tmp_path):
    p = _learned(designs["dob-rlc-memory"]).save(tmp_path / "m.npz")
    base = designs["dob-rlc-memory"].settings
    cells = design_controller(ControllerSettings(name="dob-rlc-memory",
                                                 memory_cells=2 * _cells(base)))
    _assert_refused(cells.controller(), p, "table_cells")
    p = _learned(designs["rlc-error"]).save(tmp_path / "r.npz")
    gains = design_controller(ControllerSettings(name="rlc-error", rlc_gain=0.123))
    _assert_refused(gains.controller(), p, "gains")


def _cells(settings):
    return settings.memory_cells


def test_format_version_and_missing_entries(designs, target, tmp_path):
    p = _learned(designs["dob-rlc"]).save(tmp_path / "v.npz")
    _rewrite(p, version=np.int64(9))
    _assert_refused(target, p, "version must be 2, got 9")
    _rewrite(p, version=np.int64(2), format=np.str_("something-else"))
    _assert_refused(target, p, "format must be")
    _rewrite(p, format=np.str_(learned_state.FORMAT), q_do=None)
    _assert_refused(target, p, "q_do: missing")
    # a file of the first format (no fingerprint)
    np.savez(p, name="dob-rlc", dt=target.dt, state=target.learned_state(), orders=[2.0])
    _assert_refused(target, p, "version 1")
    with zipfile.ZipFile(p, "a") as z:  # an extra entry changes nothing
        z.writestr("extra.npy", b"")
    _assert_refused(target, p, "version 1")


def _expected(i, template):
    s = template.copy()
    s[S_NUPD] = i
    s[WEIGHTS] = (i % 50) * 0.5
    s[WEIGHTS + 1] = -((i * 7) % 50) * 0.25
    return s


def test_sigkill_while_saving_leaves_a_loadable_file(designs, tmp_path):
    """A process saving in a loop, killed at 20 random moments: the file always loads and
    equals one of the states it saved."""
    design = designs["dob-rlc"]
    template = design.controller().learned_state()
    path = tmp_path / "state.npz"
    rng = random.Random(12)
    for trial in range(20):
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:  # child: save states 0, 1, 2, ... until killed
            os.close(r)
            ctrl = design.controller()
            i = trial * 100000
            try:
                while True:
                    ctrl.load_state(_expected(i, template))
                    ctrl.save(path)
                    os.write(w, b".")
                    i += 1
            finally:
                os._exit(0)
        os.close(w)
        assert os.read(r, 1) == b"."  # at least one complete save of this child
        time.sleep(rng.uniform(0.0, 0.05))
        os.kill(pid, signal.SIGKILL)
        _, status = os.waitpid(pid, 0)
        os.close(r)
        assert os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGKILL
        ctrl = design.controller()
        ctrl.load(path)
        got = ctrl.learned_state()
        i = int(got[S_NUPD])
        assert trial * 100000 <= i
        assert np.array_equal(got, _expected(i, template))
    # some kills landed inside a write: their temporary files are left, the target is whole
    assert [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


@pytest.mark.parametrize("kind", ["dob-rlc-memory", "dob-rlc-pc"])
def test_a_file_saved_before_the_reversal_model_loads(designs, tmp_path, kind):
    """A file of session 6 (no steady speed, ``gains`` without the reversal model) loads: the
    model predicts a store at a first reversal, it gives no learned value its meaning."""
    ctrl = _learned(designs[kind])
    p = ctrl.save(tmp_path / "old.npz")
    pi = ctrl.program.ints
    n_model = int(layout.len_rev_speeds.py_func(pi) + layout.len_rev_model.py_func(pi))
    assert n_model > 0
    pf = ctrl.program.floats  # the gains as session 6 wrote them: the floats' tail, no model
    old = np.concatenate([[pf[layout.P_GAIN], pf[layout.P_LEAK], float(pi[layout.I_LEAD])],
                          pf[int(layout.off_gain_speeds.py_func(pi)):pf.size - n_model]])
    with np.load(p) as f:
        state = f["state"].copy()
    state[layout.S_STEADY_SPEED] = 0.0
    _rewrite(p, state=state, gains=old)
    other = designs[kind].controller()
    other.load(p)
    assert np.array_equal(other.learned_state(), state)


@pytest.mark.parametrize("bad", [-1.0, 1e6])
def test_steady_speed_out_of_range(designs, tmp_path, bad):
    ctrl = _learned(designs["dob-rlc-memory"])
    p = ctrl.save(tmp_path / "v.npz")
    with np.load(p) as f:
        state = f["state"].copy()
    state[layout.S_STEADY_SPEED] = bad
    _rewrite(p, state=state)
    _assert_refused(_learned(designs["dob-rlc-memory"], 0.1), p, "steady_speed", "rad/s")


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_steady_speed_non_finite(designs, tmp_path, bad):
    ctrl = _learned(designs["dob-rlc-pc"])
    p = ctrl.save(tmp_path / "v.npz")
    with np.load(p) as f:
        state = f["state"].copy()
    state[layout.S_STEADY_SPEED] = bad
    _rewrite(p, state=state)
    _assert_refused(_learned(designs["dob-rlc-pc"], 0.1), p, "finite", "steady_speed")
