"""The LLM planner's command-line options, one definition shared by `plan`, `run` and `bench`.

Typer reads an option from a parameter's default, so each command takes these objects as defaults and
hands the values to `llm_planner_options`, which checks them and returns make_planner's keyword arguments
(only the ones given, so a bench record's configuration holds what the user chose).
"""

from __future__ import annotations

from typing import Any

import typer

LLM_PANEL = "LLM planner (--planner llm)"

LLM_URL = typer.Option(
    None,
    "--llm-url",
    help="OpenAI-compatible base URL (default: $CLASP_LLM_URL, else Ollama's http://localhost:11434/v1).",
    rich_help_panel=LLM_PANEL,
)
MODEL = typer.Option(
    None, "--model", "-m", help="Model name (default: $CLASP_LLM_MODEL).", rich_help_panel=LLM_PANEL
)
CONSTRAIN = typer.Option(
    "none",
    "--constrain",
    help="none, grammar (the plan grammar as GBNF) or json (the plan's JSON schema), sent in the "
    "server's own fields (see --server).",
    rich_help_panel=LLM_PANEL,
)
SERVER = typer.Option(
    "auto",
    "--server",
    help="auto (ask the server), llamacpp, vllm, ollama or openai: decides how a constraint is sent.",
    rich_help_panel=LLM_PANEL,
)
STRICT = typer.Option(
    False,
    "--strict",
    help="Fail when the server cannot apply the requested constraint (default: warn, plan unconstrained).",
    rich_help_panel=LLM_PANEL,
)
TIMEOUT = typer.Option(
    60.0, "--timeout", min=0.1, max=3600.0, help="Seconds per request.", rich_help_panel=LLM_PANEL
)
RETRIES = typer.Option(
    2,
    "--retries",
    min=0,
    max=20,
    help="Retries of a failed request, with backoff (a 429's Retry-After is honoured).",
    rich_help_panel=LLM_PANEL,
)
MAX_REPAIRS = typer.Option(
    2, "--max-repairs", min=0, max=20, help="Follow-up turns with the diagnostics.", rich_help_panel=LLM_PANEL
)
BUDGET = typer.Option(
    300.0,
    "--llm-budget",
    min=1.0,
    max=86400.0,
    help="Seconds for one planning call, retries and repairs included.",
    rich_help_panel=LLM_PANEL,
)

CONSTRAINTS = ("none", "grammar", "json")


def llm_planner_options(
    *,
    llm_url: str | None,
    model: str | None,
    constrain: str,
    server: str,
    strict: bool,
    timeout: float,
    retries: int,
    max_repairs: int,
    budget: float,
) -> dict[str, Any]:
    """make_planner("llm", ...) options from the flags; a bad choice is a usage error (exit 2)."""
    from clasp_cli.commands._common import EXIT_USAGE, fail
    from clasp_cli.planning.llm.servers import SERVERS

    if constrain not in CONSTRAINTS:
        raise fail(f"--constrain must be one of {', '.join(CONSTRAINTS)}, not {constrain!r}", code=EXIT_USAGE)
    if server not in SERVERS:
        raise fail(f"--server must be one of {', '.join(SERVERS)}, not {server!r}", code=EXIT_USAGE)
    options: dict[str, Any] = {
        "url": llm_url,
        "model": model,
        "constrain": constrain,
        "server": server,
        "strict": strict,
        "timeout_s": timeout,
        "retries": retries,
        "max_repairs": max_repairs,
        "budget_s": budget,
    }
    return {k: v for k, v in options.items() if v is not None}
