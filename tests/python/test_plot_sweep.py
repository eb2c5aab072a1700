"""tools/plot_sweep.py: the panels, lines and labels of a sweep's curves.png."""
import importlib.util
import os

import pytest

SRC = os.environ.get("RLNAV_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

matplotlib = pytest.importorskip("matplotlib")


def load():
    spec = importlib.util.spec_from_file_location("plot_sweep", os.path.join(SRC, "tools", "plot_sweep.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


HEADER = "group,panel,episode,seeds,success_iqm,success_lo,success_hi,return_iqm,return_lo,return_hi,wall_time_s,shaped\n"


def row(group, panel, ep, shaped):
    return f"{group},{panel},{ep},2,0.5,0.4,0.6,-3,-4,-2,{ep * 0.1},{shaped}\n"


def test_the_full_method_is_drawn_beside_its_ablations_and_shaped_returns_are_marked(tmp_path):
    curves = tmp_path / "curves.csv"
    text = HEADER
    for ep in (1, 100, 200):
        text += row("improved_ddpg", "the paper's algorithms; ablations", ep, 1)
        text += row("q_learning", "the paper's algorithms", ep, 0)
        text += row("q_tuned", "tuned", ep, 0)
        text += row("no_per", "ablations", ep, 1)
    curves.write_text(text)
    fig = load().figure(str(curves))
    axes = fig.axes
    assert len(axes) == 9  # three panels of three plots, in the order of the groups' first panels
    # The ablation panel (last row) has the full method's line as well as its ablation.
    labels = [line.get_label() for line in axes[6].get_lines()]
    assert labels == ["improved_ddpg", "no_per"]
    assert axes[3].get_title(loc="left") == "tuned"
    assert axes[6].get_title(loc="left") == "ablations"
    # The return column marks the shaped configurations.
    ret = [line.get_label() for line in axes[1].get_lines() if not line.get_label().startswith("_")]
    assert ret == ["improved_ddpg *"]
    # Curves start at the first episode.
    assert axes[0].get_lines()[0].get_xdata()[0] == 1


def test_usage_is_exit_2(capsys):
    assert load().main(["plot_sweep.py"]) == 2
