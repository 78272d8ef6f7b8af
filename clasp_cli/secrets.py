"""Secrets the process holds (API keys read from the environment), scrubbed from everything it shows.

A key is registered where it is read; every text clasp prints or writes passes through `scrub`
(print_json, error messages, diagnostics, atomically written files, bench records), so a server that echoes
the bearer token back into a reply or an error cannot get it onto a terminal, into result.json or into a
bench line, whichever path carried it there.
"""

from __future__ import annotations

MASK = "***"
_known: set[str] = set()
MIN_SECRET = 6  # shorter values (an empty or placeholder key) would mask ordinary text


def register(value: str | None) -> None:
    if value and len(value) >= MIN_SECRET:
        _known.add(value)


def scrub(text: str) -> str:
    for secret in _known:
        if secret in text:
            text = text.replace(secret, MASK)
    return text
