"""Accuracy of the embedded planner on the hand-written cases in tests/data/planner_cases.yaml.

    python benchmarks/planner_accuracy.py                 # lexical retrieval (default)
    python benchmarks/planner_accuracy.py --embed         # MiniLM retrieval (needs the [embed] extra)
    python benchmarks/planner_accuracy.py --write-docs    # also update the table in docs/planning.md

Prints, per category: cases, the fraction that validate (a checked plan, or a refusal where one is
expected) and the fraction whose plan matches the expected plan (same steps modulo arm order). With
--verbose, each mismatch.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = [
    ROOT / "tests" / "data" / name
    for name in (
        "planner_cases.yaml",
        "planner_cases_blind.yaml",
        "planner_cases_blind2_dev.yaml",
        "planner_cases_blind2_test.yaml",
    )
]
DOCS = ROOT / "docs" / "planning.md"
BEGIN, END = "<!-- planner-accuracy:begin -->", "<!-- planner-accuracy:end -->"


def table(rows, name: str, seconds: float) -> str:
    lines = [
        f"`{name}` ({seconds:.1f} s)",
        "",
        "| category | cases | validate | match expected |",
        "|---|---:|---:|---:|",
    ]
    for category, n, valid, match in rows:
        name = f"**{category}**" if category == "all" else category
        lines.append(f"| {name} | {n} | {valid:.1%} | {match:.1%} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--cases", type=Path, action="append", help="case file(s); default: both in tests/data"
    )
    parser.add_argument("--embed", action="store_true", help="sentence-embedding retrieval")
    parser.add_argument("--write-docs", action="store_true", help=f"update the table in {DOCS.name}")
    parser.add_argument("--verbose", "-v", action="store_true", help="show each mismatch")
    args = parser.parse_args(argv)

    from planner_cases import load_cases, run_case, summarise

    from clasp_cli.dsl.plan_text import plan_to_text
    from clasp_cli.planning import make_planner

    planner = make_planner("embedded", embed=args.embed)
    command = "python benchmarks/planner_accuracy.py" + (" --embed" if args.embed else "")
    parts = [f"Command: `{command}` (retrieval: {planner.similarity.name})"]
    mismatches = []
    for path in args.cases or CASES:
        cases = load_cases(path)
        started = time.perf_counter()
        outcomes = [run_case(planner, case) for case in cases]
        seconds = time.perf_counter() - started
        name = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
        parts.append(table(summarise(outcomes), str(name), seconds))
        mismatches += [o for o in outcomes if not o.match]
    text = "\n\n".join(parts)
    print(text)
    if args.verbose:
        for outcome in mismatches:
            print(f"\n{outcome.case.id}: {outcome.case.instruction!r}: {outcome.error or 'different plan'}")
            if outcome.plan is not None:
                print(plan_to_text(outcome.plan), end="")
    if args.write_docs:
        docs = DOCS.read_text()
        if BEGIN not in docs or END not in docs:
            print(f"{DOCS}: no {BEGIN} ... {END} markers", file=sys.stderr)
            return 1
        block = f"{BEGIN}\n{text}\n{END}"
        DOCS.write_text(re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: block, docs, flags=re.S))
    return 0


if __name__ == "__main__":
    sys.exit(main())
