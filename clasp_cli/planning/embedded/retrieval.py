"""Finding the seen task whose example plan the embedded planner adapts.

Only *seen* tasks are candidates: an unseen task's example must never reach a planner. The ranking puts
the rules' reading first (same family, then the same garment, then the most similar garment) and text
similarity last: similarity only breaks ties, and decides the family only when no rule recognised one,
and then only above a threshold (below it the planner refuses rather than guesses).

Text similarity is lexical (TF-IDF cosine over normalised words with synonyms folded together) by
default, or sentence embeddings (all-MiniLM-L6-v2, optional extra `[embed]`, see embedding.py).
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass
from typing import Protocol

from clasp_cli.dsl.files import LoadedTask
from clasp_cli.garments.ontology import CARDS, GARMENT_ALIASES
from clasp_cli.planning.reading import lexicon as lx
from clasp_cli.planning.reading.intent import normalise, strip_garment

# Which garments' examples transfer best to a garment without its own example, most similar first: a card
# fact (its `neighbours`).
GARMENT_NEIGHBOURS: dict[str, tuple[str, ...]] = {name: card.neighbours for name, card in CARDS.items()}


@dataclass
class Retrieved:
    loaded: LoadedTask
    score: float  # text similarity in [0, 1]
    phrasing: str  # the task phrasing that scored it

    @property
    def task_id(self) -> str:
        return self.loaded.task.id

    def to_dict(self) -> dict:
        return {"task": self.task_id, "score": round(self.score, 3), "phrasing": self.phrasing}


class TextSimilarity(Protocol):
    name: str
    threshold: float  # below this, a family guessed from similarity alone is refused

    def scores(self, query: str, phrasings: list[str]) -> list[float]: ...


# --- lexical -----------------------------------------------------------------------------------------
_FAMILY_OF = {phrase: family for family, phrases in lx.FAMILY_VERBS.items() for phrase in phrases}
_CANON = sorted(
    [(p, f"@{f}") for p, f in _FAMILY_OF.items()] + [(p, f"#{g}") for p, g in GARMENT_ALIASES.items()],
    key=lambda item: -len(item[0]),
)


def tokens(text: str) -> list[str]:
    """Normalised words, with family verbs and garment spellings replaced by one token each."""
    text = f" {normalise(text)} "
    for phrase, token in _CANON:
        text = re.sub(rf"(?<![a-z0-9@#]){re.escape(phrase)}(?![a-z0-9])", f" {token} ", text)
    return [w for w in text.split() if w not in lx.STOPWORDS and w not in {",", ";"}]


class LexicalSimilarity:
    """TF-IDF cosine similarity; IDF from the phrasings compared against, so common words weigh little."""

    name = "lexical"
    threshold = 0.5

    def scores(self, query: str, phrasings: list[str]) -> list[float]:
        docs = [Counter(tokens(p)) for p in phrasings]
        df = Counter(word for doc in docs for word in doc)
        n = len(docs)

        def vector(counts: Counter) -> dict[str, float]:
            return {w: c * (math.log((1 + n) / (1 + df.get(w, 0))) + 1.0) for w, c in counts.items()}

        q = vector(Counter(tokens(query)))
        out = []
        for doc in docs:
            d = vector(doc)
            dot = sum(q[w] * d.get(w, 0.0) for w in q)
            norm = math.sqrt(sum(v * v for v in q.values())) * math.sqrt(sum(v * v for v in d.values()))
            out.append(dot / norm if norm else 0.0)
        return out


# --- ranking -----------------------------------------------------------------------------------------
def _without_garment(text: str) -> str:
    return strip_garment(normalise(text)) or text


def score_tasks(query: str, tasks: list[LoadedTask], similarity: TextSimilarity) -> list[Retrieved]:
    """Each task with its best-matching phrasing's similarity to the query.

    Garment words are left out on both sides: the rules decide the garment, and a shared garment noun
    would otherwise dominate ("do something with the towel" is 0.83 from "hang up the towel" in MiniLM,
    0.32 once "towel" is out), making a threshold on the action meaningless.
    """
    phrasings = [(t, p) for t in tasks for p in t.task.instructions]
    values = (
        similarity.scores(_without_garment(query), [_without_garment(p) for _, p in phrasings])
        if phrasings
        else []
    )
    best: dict[str, Retrieved] = {}
    for (task, phrasing), value in zip(phrasings, values, strict=True):
        current = best.get(task.task.id)
        if current is None or value > current.score:
            best[task.task.id] = Retrieved(task, float(value), phrasing)
    return list(best.values())


def rank(
    query: str,
    seen: list[LoadedTask],
    family: str | None,
    garment: str | None,
    similarity: TextSimilarity,
) -> list[Retrieved]:
    """Seen tasks ordered for adaptation: family, same garment, garment neighbours, then text similarity."""
    scored = score_tasks(query, [t for t in seen if t.task.split == "seen"], similarity)
    neighbours = GARMENT_NEIGHBOURS.get(garment or "", ())

    def key(r: Retrieved) -> tuple:
        task = r.loaded.task
        same_family = family is None or task.family == family
        if task.garment == garment:
            closeness = 0
        elif task.garment in neighbours:
            closeness = 1 + neighbours.index(task.garment)
        else:
            closeness = 9
        return (not same_family, closeness, -r.score, task.id)

    return sorted(scored, key=key)
