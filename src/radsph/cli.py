"""Command line: ``radsph check|run|plot|validate|bench``.

Every user-facing error ends here as a message and an exit status, never a traceback
(a bug in radsph itself still prints one, with a request to report it).
"""

from __future__ import annotations

import argparse
import sys
import traceback

from radsph.errors import EXIT_INTERNAL, RadsphError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="radsph", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    c = sub.add_parser("check", help="read and check a starter deck, print a summary")
    c.add_argument("deck")
    c.add_argument("--engine", help="engine deck (default: ROOT_0001.rad beside the deck)")
    c.add_argument("--ignore-unsupported", action="store_true",
                   help="go on when the deck has keywords radsph does not support")

    r = sub.add_parser("run", help="run a deck to its /RUN Tstop")
    r.add_argument("deck", nargs="?")
    r.add_argument("--engine")
    r.add_argument("--out", help="output folder (default: beside the deck)")
    r.add_argument("--threads", type=int, default=None)
    r.add_argument("--ignore-unsupported", action="store_true")
    r.add_argument("--restart", help="continue from a checkpoint file")
    r.add_argument("--checkpoint-every", type=int, default=0, metavar="CYCLES")
    r.add_argument("--quiet", action="store_true", help="no progress output")

    pl = sub.add_parser("plot", help="plot columns of a ROOTT01.csv time history")
    pl.add_argument("csv")
    pl.add_argument("columns", nargs="*")
    pl.add_argument("--out", help="output folder for the PNGs")

    v = sub.add_parser("validate", help="run the validation cases and write the report")
    v.add_argument("cases", nargs="*")
    v.add_argument("--long", action="store_true", help="full resolutions and end times")
    v.add_argument("--out", default=None)
    v.add_argument("--reuse", action="store_true",
                   help="take the runs saved in OUT/records that are still valid for the "
                        "present decks and code; run only the others")
    v.add_argument("--res", default=None,
                   help="run only these resolutions now (comma-separated, or 'none' to "
                        "write the report of the saved runs only)")

    b = sub.add_parser("bench", help="run the benchmarks")
    b.add_argument("args", nargs=argparse.REMAINDER)
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "check":
            from radsph.deck.check import check_command

            return check_command(args)
        if args.command == "run":
            from radsph.cycle import run_command

            return run_command(args)
        if args.command == "plot":
            from radsph.output.plots import plot_command

            return plot_command(args)
        if args.command == "validate":
            from radsph.validation.runner import validate_command

            return validate_command(args)
        if args.command == "bench":
            from bench.__main__ import main as bench_main

            return bench_main(args.args)
    except RadsphError as exc:
        print(str(exc), file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception:  # a bug in radsph itself
        traceback.print_exc()
        print("\nINTERNAL ERROR in radsph: please report this with the deck that caused it.",
              file=sys.stderr)
        return EXIT_INTERNAL
    return 0


if __name__ == "__main__":
    sys.exit(main())
