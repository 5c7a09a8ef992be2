"""The seed paper's claims (its Figs. 6-8), reproduced with the shipped presets and the paper's own
model (fixed-φ equations, its ball and release with the spin fixed in the lane frame, σ = 0.1°).
The numbers beside the paper's are in docs/paper_claims.md."""

from __future__ import annotations

from functools import lru_cache

import bowlcore
import numpy as np
import pytest
from bowlcore import Ball, Release, SweepResult, patterns


@lru_cache(maxsize=None)
def paper_sweep(pattern: str) -> SweepResult:
    return bowlcore.sweep(Ball.paper(), patterns.load(pattern), Release.paper(), model="paper", spin="lane")


def spread(board: float, angle: float, pattern: str = "short", dev: float = 0.15) -> float:
    """Entry spread (cm) over launch-angle errors -dev, -dev/3, 0, dev/3, dev."""
    offs = []
    for d in np.linspace(-dev, dev, 7):
        s = bowlcore.simulate(Ball.paper(), patterns.load(pattern), Release.paper(board, angle + d), model="paper",
                              rtol=1e-6, sample_dt=None)
        assert s.outcome == "pins"
        offs.append(s.entry_offset_cm)
    return float(max(offs) - min(offs))


def test_a_best_chance_with_error_is_clearly_higher_on_short_than_on_flat() -> None:
    flat, short = paper_sweep("flat").best(1)[0], paper_sweep("short").best(1)[0]
    assert short["chance_with_error"] > flat["chance_with_error"] + 0.05


def test_b_flat_map_is_one_narrow_linear_band_and_short_is_wide() -> None:
    def band(r: SweepResult) -> tuple[float, float]:
        hi = r.chance_with_error > 0.5 * np.nanmax(r.chance_with_error)
        bi, aj = np.nonzero(hi)
        a = np.vstack([r.angles_deg[aj], np.ones(aj.size)]).T
        coef, *_ = np.linalg.lstsq(a, r.boards[bi], rcond=None)
        return float(coef[0]), float(np.sqrt(np.mean((a @ coef - r.boards[bi]) ** 2)))

    slope_flat, rms_flat = band(paper_sweep("flat"))
    slope_short, rms_short = band(paper_sweep("short"))
    # Flat: the high-chance cells lie on one line board ≈ slope·angle within about a board.
    assert slope_flat > 5.0 and rms_flat < 1.5
    # Short: no such line; the high-chance region is several times wider.
    assert rms_short > 3.0 * rms_flat


def test_c_best_short_line_breaks_near_the_outside_friction_edge() -> None:
    best = paper_sweep("short").best(1)[0]
    shot = bowlcore.simulate(Ball.paper(), patterns.load("short"), Release.paper(best["board"], best["angle_deg"]),
                             model="paper")
    # The short preset's outside zone is boards 3-7 (lighter oil) with its edge at board 7.5.
    assert 3.0 <= shot.breakpoint_board <= 9.0
    assert shot.breakpoint_distance_ft == pytest.approx(37.0, abs=5.0)  # where the oil ends (35 ft)


def test_d_best_line_misses_by_less_than_half_a_far_side_pocket_line() -> None:
    r = paper_sweep("short")
    best = r.best(1)[0]
    far = (r.boards[:, None] >= 25.0) & (r.outcome_class >= 2)
    i, j = np.unravel_index(np.argmax(np.where(far, r.chance_with_error, -1.0)), far.shape)
    s_best = spread(best["board"], best["angle_deg"])
    s_far = spread(float(r.boards[i]), float(r.angles_deg[j]))
    assert s_best < 0.5 * s_far, f"best line spreads {s_best:.2f} cm, far-side line {s_far:.2f} cm"
