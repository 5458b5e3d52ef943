"""Re-derive every checked equation of Sections II-III with SymPy and write what it generates:
the ops-generic laws in sptoc/laws/, docs/derivations.md and (with --json) the JSON record.
With --check nothing is written: the committed files are compared with a fresh derivation and
the command exits 1 with a diff when they differ."""

from __future__ import annotations

import sys

from sptoc.cli.common import add_json_arg


def add_arguments(p):
    p.add_argument(
        "--check",
        action="store_true",
        help="do not write; exit 1 with a diff if the committed generated files are stale",
    )
    add_json_arg(p)


def run(args) -> int:
    from sptoc.derivations import build

    secs = build.sections()
    files = build.outputs(secs)
    if args.json:
        from sptoc.cli.common import write_json

        write_json(build.record(secs), args.json)
    if args.check:
        diff = build.check(files)
        if diff:
            sys.stderr.write(diff)
            print(
                "sptoc derive --check: generated files are stale; run 'sptoc derive' and commit",
                file=sys.stderr,
            )
            return 1
        print(f"sptoc derive --check: {len(files)} generated files up to date", file=sys.stderr)
        return 0
    changed = build.write(files)
    print(
        f"sptoc derive: {len(files)} files, {len(changed)} changed"
        + (f" ({', '.join(changed)})" if changed else ""),
        file=sys.stderr,
    )
    return 0
