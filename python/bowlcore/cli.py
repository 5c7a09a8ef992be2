"""The ``bowlcore`` command.

With no arguments it simulates the seed paper's ball and release (8 m/s ≈ 17.9 mph, 416 rpm,
45° rotation, 13.3° tilt) on the ``short`` preset from board 11.5 at 1.8° and prints the shot's metrics.
"""

from __future__ import annotations

import argparse
import sys
from typing import Optional, Sequence

from . import patterns
from ._core import Ball, BowlcoreError, Release
from .shot import simulate


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"bowlcore: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="bowlcore", description="Simulate a bowling shot and print what happens at the pins.")
    sub = p.add_subparsers(dest="command")
    s = sub.add_parser("shot", help="simulate one shot (the default command)")
    for q in (p, s):
        q.add_argument("--pattern", default="short", help="preset name (%(default)s; one of: "
                       + ", ".join(patterns.names()) + ")")
        q.add_argument("--board", type=float, default=11.5, help="starting board, bowler's count (%(default)s)")
        q.add_argument("--angle", type=float, default=1.8, help="launch angle, deg toward the gutter (%(default)s)")
        q.add_argument("--speed-mph", type=float, default=8.0 / 0.44704, help="release speed, mph (17.9)")
        q.add_argument("--rev-rate", type=float, default=None, help="rev rate, rpm (the paper's 416)")
        q.add_argument("--axis-rotation", type=float, default=None, help="axis rotation, deg (the paper's 45)")
        q.add_argument("--axis-tilt", type=float, default=None, help="axis tilt, deg (the paper's 13.3)")
        q.add_argument("--hand", choices=["right", "left"], default="right", help="bowling hand (%(default)s)")
        q.add_argument("--model", choices=["rigid", "paper"], default="rigid", help="equations of motion (%(default)s)")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``bowlcore`` console command."""
    args = _parser().parse_args(argv)
    try:
        if args.pattern not in patterns.names():
            raise BowlcoreError(f"invalid --pattern = {args.pattern!r}: must be one of {', '.join(patterns.names())}")
        ball = Ball.paper()
        if args.rev_rate is None and args.axis_rotation is None and args.axis_tilt is None:
            # The paper's spin vector, fixed in the lane frame as in the paper.
            paper = Release.paper(args.board, args.angle)
            release = Release(args.board, args.angle, args.speed_mph * 0.44704, list(paper.omega), hand=args.hand)
        else:
            ref = Release.paper(args.board, 0.0)
            release = Release.from_bowler(
                args.board, args.angle, args.speed_mph,
                args.rev_rate if args.rev_rate is not None else ref.rev_rate_rpm,
                args.axis_rotation if args.axis_rotation is not None else ref.axis_rotation_deg,
                args.axis_tilt if args.axis_tilt is not None else ref.axis_tilt_deg,
                hand=args.hand,
            )
        shot = simulate(ball, patterns.load(args.pattern), release, model=args.model, sample_dt=None)
    except BowlcoreError as e:
        print(f"bowlcore: error: {e}", file=sys.stderr)
        return 2
    print(f"bowlcore shot: {args.model} model, pattern {args.pattern!r}, {args.hand}-handed, "
          f"board {release.board:g} at {release.angle_deg:g} deg, {release.speed_mph:.1f} mph, "
          f"{release.rev_rate_rpm:.0f} rpm, axis rotation {release.axis_rotation_deg:.1f} deg, "
          f"tilt {release.axis_tilt_deg:.1f} deg")
    units = {"entry_offset_cm": "cm", "entry_angle_deg": "deg", "entry_speed_mph": "mph",
             "entry_rev_rate_rpm": "rpm", "breakpoint_distance_ft": "ft", "roll_distance_ft": "ft",
             "t_roll_s": "s", "t_end_s": "s"}
    for k, v in shot.metrics().items():
        if k == "reason" and not v:
            continue
        text = f"{v:.3f}" if isinstance(v, float) else str(v)
        print(f"  {k:<24} {text} {units.get(k, '')}".rstrip())
    return 0 if shot.outcome != "error" else 1


if __name__ == "__main__":
    raise SystemExit(main())
