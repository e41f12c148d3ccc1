"""The swing's sample buffer shared by the paper's estimator and the tracker (phase/stream.py)."""

from __future__ import annotations

import numpy as np

from obstacle_phase.phase.stream import SwingBuffer


def test_a_full_buffer_keeps_every_other_sample_and_the_whole_time_span():
    buf = SwingBuffer(8)
    buf.start(0.0, 10.0)
    for i in range(1, 8):
        buf.append(float(i), 10.0 + i)
    assert buf.k == 8
    buf.append(8.0, 18.0)  # full: samples 0, 2, 4, 6 are kept, then the new one
    assert buf.k == 5
    assert buf.t[: buf.k].tolist() == [0.0, 2.0, 4.0, 6.0, 8.0]
    assert buf.v[: buf.k].tolist() == [10.0, 12.0, 14.0, 16.0, 18.0]


def test_start_and_clear_reset_the_count_without_reallocating():
    buf = SwingBuffer(4)
    t, v = buf.t, buf.v
    for i in range(11):  # thinned twice
        buf.append(float(i), float(-i))
    assert buf.t[0] == 0.0 and buf.t[buf.k - 1] == 10.0
    assert np.all(np.diff(buf.t[: buf.k]) > 0)
    buf.start(5.0, 1.0)
    assert buf.k == 1 and buf.t[0] == 5.0 and buf.v[0] == 1.0
    buf.clear()
    assert buf.k == 0
    assert buf.t is t and buf.v is v
