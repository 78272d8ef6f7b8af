"""How long do the light commands take to start, against importing their five light libraries? (issue 19)

    python benchmarks/cli_startup.py [--runs 10] [--entry clasp|module] [--cold] [--no-floor] [--json PATH]

Times, as whole processes, the baseline `python -c 'import yaml, lark, pydantic, typer, rich'` and
`clasp validate examples/fold_towel.clasp`, `clasp fmt examples/fold_towel.clasp` (fmt has no check
flag: it prints the YAML form), `clasp schema plan` and `clasp tasks list` (stdout a pipe, so its plain
form). Each round runs every command once, the order rotated from round to round, so that a slow spell of
the machine hits all of them alike; one untimed round first warms the page cache and clasp's user cache
(parsed grammar and library files). Prints the median wall time of each, its ratio to the baseline's
median and the median of the per-round (paired) ratios. The target is 1.5. Two last rows, the floors,
are a typer app with `clasp validate`'s parameters printing one line through rich, no clasp code: what any
such command costs; and the same app validating one small pydantic model first, which is what any command
that validates with pydantic costs (the baseline's `import pydantic` is lazy: it loads none of BaseModel's
machinery). --no-floor leaves them out.

--entry clasp (the default) runs the `clasp` console script beside this Python (what users run);
--entry module runs `python -m clasp_cli`. --cold gives every clasp run an empty cache folder
(CLASP_CACHE_DIR), the first run after an install or an edit of a library file.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
BASELINE = "import yaml, lark, pydantic, typer, rich"
# A reference, not a target: the least any typer command with `clasp validate`'s parameters that prints
# one line through a rich console costs with typer 0.29 (its parameters are coerced by pydantic
# TypeAdapters, which load pydantic's schema machinery and importlib.metadata; `import rich` does not
# load rich.console). No clasp code runs.
FLOOR = """
from pathlib import Path
import lark, pydantic, typer, yaml
from rich.console import Console
app = typer.Typer(rich_markup_mode="rich", pretty_exceptions_enable=False)
@app.callback()
def root(quiet: bool = typer.Option(False, "-q")) -> None: ...
@app.command()
def validate(files: list[Path] = typer.Argument(...), task: str | None = typer.Option(None, "--task"),
             keypoints: Path | None = typer.Option(None, "--keypoints"),
             as_json: bool = typer.Option(False, "--json")) -> None:
    for path in files:
        Console(highlight=False).print(f"[green]ok[/] {path}")
app(["validate", "examples/fold_towel.clasp"])
"""
# The same app, validating a two-field pydantic model before it prints: BaseModel's first use loads
# pydantic's model machinery and pydantic-core's schema builder, which `import pydantic` does not.
FLOOR_MODEL = FLOOR.replace(
    "    for path in files:",
    "    class Checked(pydantic.BaseModel):\n        name: str\n        steps: list[str] = []\n"
    "    Checked.model_validate({'name': 'x', 'steps': ['a']})\n    for path in files:",
)
COMMANDS: dict[str, list[str]] = {
    "validate": ["validate", "examples/fold_towel.clasp"],
    "fmt": ["fmt", "examples/fold_towel.clasp"],
    "schema": ["schema", "plan"],
    "tasks list": ["tasks", "list"],
}


def clasp_prefix(entry: str) -> list[str]:
    if entry == "module":
        return [sys.executable, "-m", "clasp_cli"]
    script = Path(sys.executable).parent / "clasp"
    found = str(script) if script.exists() else shutil.which("clasp")
    if found is None:
        raise SystemExit("no `clasp` script beside this Python: install the package, or use --entry module")
    return [found]


def timed(command: list[str], env: dict[str, str]) -> float:
    started = time.perf_counter()
    done = subprocess.run(command, cwd=REPO, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - started
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} exited {done.returncode}: {done.stderr.decode()[-500:]}")
    return wall


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=10, help="timed rounds (each runs every command once)")
    parser.add_argument("--entry", choices=("clasp", "module"), default="clasp")
    parser.add_argument("--cold", action="store_true", help="an empty clasp cache folder for every run")
    parser.add_argument("--no-floor", action="store_true", help="leave out the two reference rows")
    parser.add_argument("--json", type=Path, default=None, help="also write the results here")
    args = parser.parse_args()

    prefix = clasp_prefix(args.entry)
    commands = {"baseline (5 imports)": [sys.executable, "-c", BASELINE]}
    commands |= {name: prefix + argv for name, argv in COMMANDS.items()}
    if not args.no_floor:
        commands["floor (typer+rich app)"] = [sys.executable, "-c", FLOOR]
        commands["floor + a pydantic model"] = [sys.executable, "-c", FLOOR_MODEL]
    names = list(commands)
    walls: dict[str, list[float]] = {name: [] for name in names}
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, CLASP_CACHE_DIR=str(Path(tmp) / "cache"))
        # An installed package has its bytecode; with PYTHONDONTWRITEBYTECODE set (as on these machines)
        # every module edited since its last .pyc would be compiled again on every run.
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        for name in names:  # warm-up, untimed
            timed(commands[name], env)
        for round_ in range(args.runs):
            shift = round_ % len(names)
            for name in names[shift:] + names[:shift]:
                run_env = env
                if args.cold and name != names[0]:
                    run_env = dict(env, CLASP_CACHE_DIR=tempfile.mkdtemp(dir=tmp))
                walls[name].append(timed(commands[name], run_env))
    base = walls[names[0]]
    rows = []
    for name in names:
        paired = [w / b for w, b in zip(walls[name], base, strict=True)]
        rows.append(
            {
                "command": name,
                "median_ms": round(1000 * statistics.median(walls[name]), 1),
                "min_ms": round(1000 * min(walls[name]), 1),
                "ratio_of_medians": round(statistics.median(walls[name]) / statistics.median(base), 2),
                "paired_ratio_median": round(statistics.median(paired), 2),
            }
        )
    print(f"{'command':<22} {'median ms':>10} {'min ms':>8} {'ratio':>6} {'paired':>7}")
    for row in rows:
        print(
            f"{row['command']:<22} {row['median_ms']:>10.1f} {row['min_ms']:>8.1f} "
            f"{row['ratio_of_medians']:>6.2f} {row['paired_ratio_median']:>7.2f}"
        )
    result = {
        "runs": args.runs,
        "entry": " ".join(Path(p).name if i == 0 else p for i, p in enumerate(prefix)),
        "cold_cache": args.cold,
        "python": platform.python_version(),
        "machine": f"{os.cpu_count()}-core {platform.machine()}",
        "load_average": [round(x, 2) for x in os.getloadavg()],
        "rows": rows,
        "samples_ms": {name: [round(1000 * w, 1) for w in walls[name]] for name in names},
    }
    if args.json is not None:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
