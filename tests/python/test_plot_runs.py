"""tools/plot_runs.py: one line per run folder in each of its three plots."""
import importlib.util
import os

import pytest

SRC = os.environ.get("RLNAV_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

matplotlib = pytest.importorskip("matplotlib")


def load():
    spec = importlib.util.spec_from_file_location("plot_runs", os.path.join(SRC, "tools", "plot_runs.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_one_line_per_run_in_each_plot(tmp_path):
    curves = tmp_path / "c.csv"
    text = "run,episode,success,return,steps,wall_time_s\n"
    for run in ("a", "b"):
        for ep in (1, 2, 3):
            text += f"{run},{ep},0.5,-2,30,{ep}\n"
    curves.write_text(text)
    fig = load().figure(str(curves))
    assert len(fig.axes) == 3
    for ax in fig.axes:
        assert len(ax.get_lines()) == 2
    assert [line.get_label() for line in fig.axes[0].get_lines()] == ["a", "b"]
    assert list(fig.axes[2].get_lines()[0].get_ydata()) == [30, 30, 30]


def test_usage_is_exit_2():
    assert load().main(["plot_runs.py"]) == 2
