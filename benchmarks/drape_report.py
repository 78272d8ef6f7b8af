"""What the drape check read in hanging bench records, and what became of each trial.

    python benchmarks/drape_report.py docs/bench/hang-drape-*.jsonl

For each file: every first drape reading (stretch near the grippers, share of the garment past the bar)
with the trial's outcome, then the re-drapes (cycles of kind `redrape`) and how many of those trials hung.
The thresholds in primitives/release.yaml were chosen from these readings.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("records", nargs="+", type=Path)
    args = parser.parse_args()
    for path in args.records:
        rows, redrapes = [], []
        for line in path.read_text().splitlines():
            record = json.loads(line)
            cycles = record.get("cycles") or []
            if cycles and cycles[0].get("drape"):
                first = cycles[0]["drape"]
                snag = "snagged" in (cycles[0].get("error") or "")
                rows.append((first["stretch"], first["past_share"], snag, record["success"], record["task"]))
            redrapes += [
                (record["success"], c["drape"])
                for c in cycles[1:]
                if c["kind"] == "redrape" and c.get("drape")
            ]
        print(f"{path}: {len(rows)} trials read the drape sensor")
        for group, label in ((False, "let go"), (True, "found snagged")):
            picked = [r for r in rows if r[2] == group]
            if picked:
                stretch = [r[0] for r in picked]
                past = [r[1] for r in picked]
                hung = sum(r[3] for r in picked)
                print(f"  {label}: {len(picked)}, stretch {min(stretch):.2f}-{max(stretch):.2f}x, "
                      f"past the bar {min(past):.2f}-{max(past):.2f}, hung in the end {hung}")  # fmt: skip
        if redrapes:
            print(f"  re-drapes: {len(redrapes)}, of those trials hung: {sum(s for s, _ in redrapes)}")


if __name__ == "__main__":
    main()
