"""Command line: `flexwing baseflow CASE.yaml --out BASE.nc`, `flexwing dns CASE.yaml --out RUN.nc
--baseflow BASE.nc`, `flexwing steady CASE.yaml --out STEADY.nc` (plate held at constant inputs),
`flexwing check CASE.yaml`, `flexwing config-doc > config/README.md` (the config keys),
`flexwing doc-tables` (the docs' result tables from docs/results/*.csv).
Progress goes to stderr; a bad case fails before any compute, naming the key, and so does a
damaged or foreign base-flow or controller file, naming the file (exit status 2); a
diverging run stops with the step, time and location of the failure (exit status 3); an
output that cannot be written (a full disk) leaves the previous file unchanged (exit status 4).
"""

from __future__ import annotations

import argparse
import sys

from .runtime import configure


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="flexwing", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    b = sub.add_parser("baseflow", help="converge the steady base flow of a case")
    b.add_argument("case", help="case YAML file")
    b.add_argument("--out", required=True, help="output netCDF (base flow)")
    d = sub.add_parser("dns", help="forced DNS run from a base flow")
    d.add_argument("case", help="case YAML file")
    d.add_argument("--out", required=True, help="output netCDF (run file)")
    d.add_argument("--baseflow", help="base-flow netCDF (computed first when missing)")
    d.add_argument(
        "--controller", help="controller netCDF (flexwing.discrete): run the loop closed"
    )
    st = sub.add_parser("steady", help="steady flow past the plate held at constant inputs")
    st.add_argument("case", help="case YAML file (inputs of kind 'constant')")
    st.add_argument("--out", required=True, help="output netCDF (steady flow, lift, drag)")
    for s in (b, d, st):
        s.add_argument("--checkpoint", help="checkpoint file (default OUT.ckpt.npz)")
    for s in (b, st):
        s.add_argument(
            "--initial",
            help="start from this converged flow file (e.g. a coarser grid's) instead of an "
            "impulsive start",
        )
    c = sub.add_parser("check", help="validate a case file and print the time-step limits")
    c.add_argument("case")
    cd = sub.add_parser(
        "config-doc", help="print the reference of every campaign config key (Markdown)"
    )
    cd.add_argument(
        "--schema",
        default="workflow/schemas/config.schema.yaml",
        help="the campaign schema (default: %(default)s, from the repository root)",
    )
    t = sub.add_parser(
        "doc-tables",
        help="regenerate the result tables of README.md and docs/ from docs/results/*.csv",
    )
    t.add_argument("--root", default=".", help="the repository root (default: %(default)s)")
    t.add_argument("--check", action="store_true", help="only report files that differ (exit 1)")
    return p


def _doc_tables(args) -> int:
    from pathlib import Path

    from .doctables import update

    changed = update(Path(args.root), check=args.check)
    for path in changed:
        print(f"{'differs' if args.check else 'rewrote'}: {path}")
    return 1 if (args.check and changed) else 0


def main(argv=None) -> int:
    configure(figures=False)  # the numerics' process-wide settings, before any kernel runs
    args = _parser().parse_args(argv)
    if args.command == "config-doc":
        from .config import schema_markdown

        sys.stdout.write(schema_markdown(args.schema))
        return 0
    if args.command == "doc-tables":
        return _doc_tables(args)
    from pathlib import Path

    from .dns import CaseError, ConvergenceError, DivergenceError, load_case
    from .dns.initial import InitialStateError
    from .dns.run import run_baseflow, run_forced, run_steady
    from .ncio import DataFileError, OutputWriteError

    try:
        case = load_case(args.case)
        if args.command == "check":
            from .dns.case import stability_limit

            print(
                f"{args.case}: valid; free-stream stability limit dt = {stability_limit(case):.3e}"
            )
            return 0
        if args.command == "baseflow":
            run_baseflow(
                case,
                args.out,
                log=sys.stderr,
                checkpoint_path=args.checkpoint,
                initial=args.initial,
            )
        elif args.command == "steady":
            ds = run_steady(
                case,
                args.out,
                log=sys.stderr,
                checkpoint_path=args.checkpoint,
                initial=args.initial,
            )
            print(
                f"C_L = {ds.attrs['cl']:+.6e} (body kernel), {ds.attrs['cl_cv']:+.6e} "
                f"(momentum balance); C_D = {ds.attrs['cd']:.6e}, {ds.attrs['cd_cv']:.6e}"
            )
        else:
            base = args.baseflow or str(Path(args.out).with_name(Path(args.out).stem + "_base.nc"))
            if not Path(base).exists():
                run_baseflow(case, base, log=sys.stderr)
            run_forced(
                case, args.out, base, log=sys.stderr, checkpoint_path=args.checkpoint,
                controller=args.controller,
            )  # fmt: skip
    except CaseError as exc:
        print(f"flexwing: invalid case: {exc}", file=sys.stderr)
        return 2
    except InitialStateError as exc:
        print(f"flexwing: bad --initial: {exc}", file=sys.stderr)
        return 2
    except DataFileError as exc:
        print(f"flexwing: bad input file: {exc}", file=sys.stderr)
        return 2
    except (DivergenceError, ConvergenceError) as exc:
        print(f"flexwing: run failed: {exc}", file=sys.stderr)
        return 3
    except OutputWriteError as exc:
        print(f"flexwing: {exc}", file=sys.stderr)
        return 4
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
