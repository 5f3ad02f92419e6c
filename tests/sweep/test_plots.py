"""The sweep's figures: the heatmap's cells (medians of the converged cases, non-converged
cells marked) and one panel per learning controller on a shared scale."""

import warnings

import numpy as np
import pandas as pd
import pytest

from hdtorque.plots.sweep import _cells, _median_grid, plot_heatmap, plot_reduction_hist

KX, KY = "plant.stiffness_scale", "plant.inertia_scale"


def _rows():
    rows = []
    for name, offset in (("dob-rlc", 0.0), ("dob-rlc-pc", -5.0)):
        for x in (0.9, 1.1):
            for y in (0.8, 1.2):
                for rep in range(3):  # three cases per cell: reductions -10, -20, -30 + offset
                    conv = not (name == "dob-rlc" and x == 0.9 and y == 1.2 and rep == 0)
                    rows.append({"controller": name, KX: x, KY: y, "converged": conv,
                                 "reduction_db": np.nan if not conv
                                 else -10.0 * (rep + 1) + offset + 40 * (x == 1.1 and y == 1.2)})
    return pd.DataFrame(rows)


def test_a_cell_is_the_median_of_its_converged_cases_and_marks_the_others():
    df = _rows()
    d = df[df["controller"] == "dob-rlc"]
    ix, cx = _cells(d[KX].to_numpy(float))
    iy, cy = _cells(d[KY].to_numpy(float))
    assert list(cx) == [0.9, 1.1] and list(cy) == [0.8, 1.2]
    grid, bad, empty = _median_grid(d, ix, iy, (2, 2))
    # rows are y, columns x; (x 0.9, y 1.2) lost its first case: median of -20 and -30
    np.testing.assert_allclose(grid, [[-20.0, -20.0], [-25.0, 20.0]])
    assert bad.tolist() == [[False, False], [True, False]]
    assert not empty.any()


def test_a_sampled_key_is_binned_a_grid_key_is_not():
    rng = np.random.default_rng(0)
    sampled = rng.uniform(0.9, 1.1, 100)
    idx, centres = _cells(sampled, grid=False)
    assert centres.size == 5 and idx.min() == 0 and idx.max() == 4  # sqrt(100 / 4) bins
    idx, centres = _cells(sampled[:12], grid=False)  # 12 samples: 3 bins, not 12 categories
    assert centres.size == 3
    grid = np.repeat(np.linspace(0.8, 1.2, 25), 4)  # 25 grid values: a cell each
    idx, centres = _cells(grid, grid=True)
    assert centres.size == 25 and np.array_equal(centres[idx], grid)


@pytest.mark.parametrize("controllers", ["dob-rlc", ["dob-rlc", "dob-rlc-pc"]])
def test_the_heatmap_and_histogram_are_written_without_warnings(tmp_path, controllers):
    df = _rows()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        path = plot_heatmap(df, (KX, KY), controllers, tmp_path / "heatmap.png", title="t")
        hist = plot_reduction_hist(df, ["dob-rlc", "dob-rlc-pc"], tmp_path / "hist.png")
    assert path.stat().st_size > 2000 and hist.stat().st_size > 2000


def test_each_controller_has_its_panel(tmp_path, monkeypatch):
    import matplotlib.figure

    seen = []
    save = matplotlib.figure.Figure.savefig

    def spy(fig, *a, **k):
        seen.append([ax.get_title() for ax in fig.axes if ax.get_title()])
        return save(fig, *a, **k)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", spy)
    plot_heatmap(_rows(), (KX, KY), ["dob-rlc", "dob-rlc-pc"], tmp_path / "h.png")
    assert seen == [["dob-rlc", "dob-rlc-pc"]]


def test_the_histogram_has_one_set_of_bins(tmp_path, monkeypatch):
    import matplotlib.axes

    calls = []
    hist = matplotlib.axes.Axes.hist

    def spy(ax, x, *a, **k):
        calls.append((x, k["label"]))
        return hist(ax, x, *a, **k)

    monkeypatch.setattr(matplotlib.axes.Axes, "hist", spy)
    plot_reduction_hist(_rows(), ["dob-rlc", "dob-rlc-pc"], tmp_path / "h.png")
    # both controllers in one call (one set of bins), each with its converged cases only
    (data, labels), = calls
    assert [len(x) for x in data] == [11, 12]
    assert labels == ["dob-rlc (11 converged of 12)", "dob-rlc-pc (12 converged of 12)"]
