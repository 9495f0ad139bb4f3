"""The P/M/E timeline: totals, the rendered bars, and the PNG writer."""

from __future__ import annotations

import zlib

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from deploy.png import png_bytes
from domain.errors import InvalidValue
from domain.report.timeline import COLOURS, ActionTiming, render, totals

durations = st.floats(0.0, 10.0)


@given(st.lists(st.tuples(durations, durations, durations), min_size=1, max_size=6))
def test_totals_add_up_and_span_covers_the_sequence(phases) -> None:  # type: ignore[no-untyped-def]
    timings, start = [], 0.0
    for i, (p, m, e) in enumerate(phases):
        timings.append(ActionTiming(f"a{i}", start, p, m, e))
        start += p + m + e
    t = totals(timings)
    assert t["P"] == pytest.approx(sum(p for p, _, _ in phases))
    assert t["span"] == pytest.approx(start)


def test_each_row_shows_its_phases_in_order() -> None:
    image = render([ActionTiming("reach", 0.0, 1.0, 1.0, 2.0), ActionTiming("pick", 4.0, 0.0, 1.0, 3.0)], width=808,
                   labels=False)
    row0 = image[8 + 14]
    # 8 s span over 792 px: 99 px per second
    assert tuple(row0[8 + 50]) == COLOURS["P"] and tuple(row0[8 + 150]) == COLOURS["M"] and tuple(row0[8 + 300]) == COLOURS["E"]
    row1 = image[8 + 28 + 14]
    assert tuple(row1[8 + 300]) == (255, 255, 255) and tuple(row1[8 + 450]) == COLOURS["M"]


def test_bad_timings_are_rejected() -> None:
    with pytest.raises(InvalidValue, match="execution_s"):
        ActionTiming("x", 0.0, 0.0, 0.0, -1.0)


def test_png_is_a_valid_rgb_png_of_the_image() -> None:
    image = np.random.default_rng(0).integers(0, 255, (5, 7, 3), dtype=np.uint8)
    data = png_bytes(image)
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (7, 5)
    idat = data.index(b"IDAT")
    length = int.from_bytes(data[idat - 4 : idat], "big")
    raw = zlib.decompress(data[idat + 4 : idat + 4 + length])
    rows = np.frombuffer(raw, np.uint8).reshape(5, 1 + 7 * 3)
    assert np.array_equal(rows[:, 1:].reshape(5, 7, 3), image) and not rows[:, 0].any()


def test_labelled_rows_name_their_action_and_a_failure_is_named_in_red() -> None:
    from domain.report.timeline import FAILED, HEADER_PX, LABEL_PX

    timings = [ActionTiming("reach_grasp", 0.0, 0.5, 1.0, 20.0), ActionTiming("pour", 21.5, 0.0, 0.3, 12.0, "failed")]
    image = render(timings, width=900)
    for i, colour in enumerate(((0, 0, 0), FAILED)):
        band = image[8 + HEADER_PX + i * 28 + 4: 8 + HEADER_PX + (i + 1) * 28 - 4, 8:8 + LABEL_PX - 8]
        assert (band == colour).all(axis=2).any(), f"row {i} has no label drawn in {colour}"
    unlabelled = render([ActionTiming("pour", 0.0, 0.0, 0.3, 12.0)], width=900, labels=False)
    assert not (unlabelled == (0, 0, 0)).all(axis=2).any()  # bars only, no text or axis
    axis_rows = [r for r in range(image.shape[0]) if (image[r, 8 + LABEL_PX: 892] == 0).all()]
    assert axis_rows, "no time axis line"


@given(st.text(max_size=20), st.integers(-50, 950), st.integers(-20, 60), st.integers(1, 3))
def test_text_drawn_anywhere_is_clipped_to_the_image(text: str, x: int, y: int, scale: int) -> None:
    from domain.report.glyphs import GLYPHS, draw_text, text_width

    image = np.full((40, 900, 3), 255, np.uint8)
    draw_text(image, text, x, y, (1, 2, 3), scale)
    drawn = (image == (1, 2, 3)).all(axis=2)
    if drawn.any():
        cols = np.nonzero(drawn.any(axis=0))[0]
        assert cols.min() >= max(0, x) and cols.max() < x + text_width(text, scale) + scale
    if x >= 0 and x + text_width(text, scale) <= 900 and y >= 0 and y + 7 * scale <= 40:
        assert drawn.sum() == sum(int(GLYPHS.get(c, GLYPHS["?"]).sum()) for c in text.lower()) * scale * scale
