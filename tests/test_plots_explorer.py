"""The course's explorers: sliders over a figure builder, or the static figure."""

from __future__ import annotations

import pytest

from fdlab.plots import explorer as ex


def _draw_recorder(calls: list[dict[str, float]]):
    from fdlab.plots.core import new_figure

    def draw(alpha: float, current: float):
        calls.append({"alpha": alpha, "current": current})
        fig, ax = new_figure()
        ax.plot([0.0, 1.0], [alpha, current])
        return fig

    return draw


def test_static_fallback_draws_the_starting_values(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FDLAB_WIDGETS", "0")
    calls: list[dict[str, float]] = []
    fig = ex.explore(
        _draw_recorder(calls),
        alpha=ex.Slider(1.0, 100.0, 1.0, 5.0),
        current=ex.Slider(0.0, 25.0, 0.5, 20.0),
    )
    assert calls == [{"alpha": 5.0, "current": 20.0}]
    assert fig.axes[0].lines[0].get_ydata().tolist() == [5.0, 20.0]


def test_widgets_draw_once_and_redraw_on_change(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("ipywidgets", reason="ipywidgets is in the notebooks and test extras")
    monkeypatch.setenv("FDLAB_WIDGETS", "1")
    calls: list[dict[str, float]] = []
    box = ex.explore(
        _draw_recorder(calls),
        alpha=ex.Slider(1.0, 100.0, 1.0, 5.0, "α"),
        current=ex.Slider(0.0, 25.0, 0.5, 20.0),
    )
    sliders = box.children[:2]
    assert [s.description for s in sliders] == ["α", "current"]
    assert calls == [{"alpha": 5.0, "current": 20.0}]
    sliders[1].value = 10.0
    assert calls[-1] == {"alpha": 5.0, "current": 10.0}


@pytest.mark.parametrize(
    ("args", "field"),
    [
        ((1.0, 1.0, 0.1, 1.0), "low < high"),
        ((0.0, 1.0, 0.0, 0.5), "step"),
        ((0.0, 1.0, 2.0, 0.5), "step"),
        ((0.0, 1.0, 0.1, 2.0), "value"),
        ((0.0, float("nan"), 0.1, 0.5), "high"),
    ],
)
def test_bad_sliders_are_refused_naming_the_field(args: tuple, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        ex.Slider(*args)


def test_explore_needs_sliders() -> None:
    with pytest.raises(ValueError, match="Slider"):
        ex.explore(lambda: None)
    with pytest.raises(ValueError, match="alpha must be a Slider"):
        ex.explore(lambda alpha: alpha, alpha=3.0)  # type: ignore[arg-type]
