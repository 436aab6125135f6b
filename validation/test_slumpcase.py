"""The slump cases' shared readings (validation/slumpcase.py), on a spread history made up to have a known answer.

Setup: a diameter reading of 0.40, 0.45, 0.55 and 0.60 m at 0.0, 0.5, 1.0 and 1.5 s. Reference: it reaches 0.5 m
at 0.75 s, by linear interpolation between the samples that bracket it, as solver.measure.slump reads EN 12350-8's t500.
"""
import pytest

from validation import slumpcase

SPREAD = {"spread": {"t": [0.0, 0.5, 1.0, 1.5], "diameter_m": [0.40, 0.45, 0.55, 0.60]}}


def test_the_time_to_a_500_mm_diameter_is_read_between_the_samples():
    assert slumpcase.diameter_time(SPREAD) == pytest.approx(0.75)
    assert slumpcase.diameter_time(SPREAD | {"lift_start_s": 0.25}) == pytest.approx(0.5)  # counted from the lift
    assert slumpcase.diameter_time(SPREAD, diameter=0.7) is None  # never reached


def test_a_time_in_a_table_has_two_decimals_or_a_dash():
    assert (slumpcase.seconds(2.2), slumpcase.seconds(None)) == ("2.20", "—")


def test_a_figure_time_past_a_runs_end_is_its_last_frame_or_left_out_while_it_runs():
    """Figs. 6-16 at 0.2, 3 and 17 s. Verdict: a run that stopped at 3 s shows its last frame for 17 s; a run stored
    unfinished at 3 s (``--stored``) has no 17-s picture yet, rather than its 3-s frame twice."""
    stopped = {"time_s": 3.0, "status": "finished"}
    assert slumpcase.moments(stopped, (0.2, 3.0, 17.0)) == [("t = 0.2 s", 0.2), ("t = 3 s", 3.0), ("t = 3 s", 3.0)]
    assert slumpcase.moments(stopped | {"status": "running"}, (0.2, 3.0, 17.0)) == [("t = 0.2 s", 0.2), ("t = 3 s", 3.0)]
