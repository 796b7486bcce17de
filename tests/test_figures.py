"""Figs. 6–9 (bench/figures.py): units on every axis, one letter per panel, joint names, both errors of
Fig. 7 and both laws of Fig. 8 drawn; the weight-settling measure of Fig. 9 (bench/analysis.py)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from bench import analysis, figures
from bench.paths import FMU_DIR
from bench.recording import Result
from bench.scenarios import MODES, circle


def test_weight_change_is_the_relative_change_over_the_window():
    time = np.arange(0.0, 10.001, 0.5)
    signals = {f"controller.{s}.weight_norm[{k}]": (1.0 + time) * k for s in analysis.SIDES for k in (1, 2, 3)}
    r = Result("synthetic", "gann", time, signals, {}, 1.0)
    change = analysis.weight_change(r, 5.0)
    assert np.isnan(change[time < 5.0]).all()
    assert change[-1] == pytest.approx(np.full(6, (11.0 - 6.0) / 11.0))
    assert change[time == 5.0][0] == pytest.approx(np.full(6, 5.0 / 6.0))


@pytest.fixture(scope="module")
def short_runs() -> dict[str, Result]:
    if not (FMU_DIR / "GannController.fmu").exists():
        pytest.skip("FMUs not built: run `./run build` first")
    from bench.master import run

    return {mode: run(circle(mode, duration=6.0)) for mode in MODES}


@pytest.fixture
def drawn(monkeypatch) -> list:
    """The figures the functions draw, kept open instead of saved."""
    figs: list = []
    monkeypatch.setattr(figures, "_save", lambda fig, path: figs.append(fig) or path)
    yield figs
    for fig in figs:
        figures.plt.close(fig)


def texts(fig) -> tuple[list[str], list[str]]:
    """Panel titles and legend entries of a figure."""
    titles = [ax.get_title() for ax in fig.axes]
    legends = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    return titles, legends


@pytest.mark.parametrize("name", ["fig6_tracking", "fig7_errors", "fig7_errors_steady", "fig8_torques_forces",
                                  "fig9_joints_weights"])
def test_every_panel_has_units_and_its_own_letter(short_runs, drawn, tmp_path, name):
    getattr(figures, name)(short_runs, tmp_path / "f.png")
    (fig,) = drawn
    for ax in fig.axes:
        assert re.search(r"\(.+\)", ax.get_xlabel()) and re.search(r"\(.+\)", ax.get_ylabel()), ax.get_title()
    letters = [re.match(r"\(([a-z])\)", title).group(1) for title in texts(fig)[0]]
    assert len(letters) == len(set(letters)) == len(fig.axes)


def test_fig7_shows_both_errors_the_zoom_and_u2s_exit(short_runs, drawn, tmp_path):
    figures.fig7_errors(short_runs, tmp_path / "f.png")
    titles, legends = texts(drawn[0])
    assert any("controller's e" in t for t in legends) and any("true e" in t for t in legends)
    assert sum("zoom" in t for t in titles) == 3 * len(MODES)
    exits = [t.get_text() for ax in drawn[0].axes for t in ax.texts if "leaves the funnel" in t.get_text()]
    assert exits, "u2's exit from the y funnel is not marked"


def test_fig8_draws_gann_and_u1_joint_names_and_f_against_f_d(short_runs, drawn, tmp_path):
    figures.fig8_torques_forces(short_runs, tmp_path / "f.png")
    titles, legends = texts(drawn[0])
    assert any(t.startswith("(a) gann") for t in titles) and any("u1" in t for t in titles)
    assert {"τ s0", "τ e1", "τ w1"} <= set(legends)
    assert {"f_1,y (plant)", "f_d1,y = 3 N"} <= set(legends)


def test_fig9_names_the_joints_and_states_the_settling(short_runs, drawn, tmp_path):
    figures.fig9_joints_weights(short_runs, tmp_path / "f.png")
    _, legends = texts(drawn[0])
    assert {"q left s0", "q right w1", "‖Ŵ‖ left e1"} <= set(legends)
    change = analysis.weight_change(short_runs["gann"])[-1]
    note = " ".join(t.get_text() for ax in drawn[0].axes for t in ax.texts)
    assert f"{change.min():+.1%}" in note and f"{change.max():+.1%}" in note
