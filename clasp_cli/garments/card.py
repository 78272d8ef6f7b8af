"""A garment card: everything CLASP knows about one garment category, in one place.

Each category is one module in `clasp_cli/garments/cards/` defining `CARD = GarmentCard(...)`: its
keypoint descriptors (in the detector's channel order), the words people use for it and its parts, its
sewing pattern (a function of a numpy Generator that draws one instance's outline), the mesh seed, and
the few planning facts that are choices rather than geometry (which edges a flattening cycle lays out,
which parts stick out of the body). Everything geometric the planner needs (nominal layouts, outlines,
area factors) is derived from the pattern (clasp_cli/garments/derived.py), never copied.

Plain data without numpy, so that reading the ontology (e.g. `clasp validate`) stays light; a card's
pattern imports numpy when it is called.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from clasp_cli.garments.patterns import Outline


@dataclass(frozen=True)
class GarmentCard:
    """One garment category. Field comments say who reads each fact."""

    name: str  # canonical id: task ids, plan files and the detector use it ("tshirt")
    display_name: str  # for people: bench tables, pictures ("T-shirt")
    # Position of this category's block of heatmap channels: never change it, new cards take the next.
    channel_order: int
    # Keypoint descriptors in heatmap channel order: never reorder, append instead.
    descriptors: tuple[str, ...]
    pattern: Callable[[Any], Outline]  # numpy Generator -> the outline of one instance
    mesh_seed: int  # seeds the instances' shape parameters with the variant index: never change it
    aliases: tuple[str, ...] = ()  # other spellings of the category ("t shirt", "tee")
    descriptor_aliases: Mapping[str, str] = field(default_factory=dict)  # spelling -> descriptor
    # The planner's idealised drawing of the flat garment: descriptor -> (x, y) in the keypoints' unit box,
    # x right, y down (symmetric, straight-sided), the frame plan geometry is named in without detected
    # keypoints. Drawn, not measured, so that plans read as people write them ("between the sleeves"); a
    # test holds every point within 0.15 of the pattern's mean layout (clasp_cli/garments/derived.py).
    drawing: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    # The drawing's (width, height) in metres: what "leave 5 cm" is a fraction of when no keypoints give
    # the real size (the hand-written planner cases were written against these sizes).
    drawing_size_m: tuple[float, float] = (0.5, 0.5)
    # The opening (collar, waist) and the opposite end: they orient the garment's own frame.
    top: tuple[str, ...] = ()
    bottom: tuple[str, ...] = ()
    appendages: tuple[str, ...] = ()  # parts sticking out of the body: fractions are measured without them
    # Parts that swing about the body on a flat garment (sleeves, legs): each the outline between two of
    # its vertices, (from, to) counter-clockwise, turning about their midpoint. The closed loop's
    # silhouette fit (clasp_cli/perception/silhouette.py) turns them, so that a flat garment whose sleeve lies
    # along its body still reads as flat.
    limbs: tuple[tuple[str, str], ...] = ()
    # Pairs of keypoints a flattening cycle holds apart, best first when `lay_edges_ranked`.
    lay_edges: tuple[tuple[str, str], ...] = ()
    lay_edges_ranked: bool = True
    grasp_parts: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # "by the waist" -> keypoints
    part_sides: Mapping[str, str] = field(default_factory=dict)  # "the hem" -> "bottom"
    # Part words that name this garment when the instruction does not ("fold the sleeves" -> tshirt);
    # the first card (in channel order) claiming a word wins.
    implied_by: tuple[str, ...] = ()
    # Garments whose example plans transfer best when this one has none, most similar first.
    neighbours: tuple[str, ...] = ()

    def problems(self) -> list[str]:
        """What is inconsistent within this card (names used that are not descriptors, duplicates)."""
        out: list[str] = []
        names = set(self.descriptors)
        if len(names) != len(self.descriptors):
            out.append("a descriptor is listed twice")
        if "center" not in names:
            out.append("no 'center' descriptor (the closed loop and the fold criteria use it)")

        def check(where: str, used: tuple[str, ...] | list[str]) -> None:
            for name in used:
                if name not in names:
                    out.append(f"{where} names {name!r}, which is not one of its descriptors")

        if set(self.drawing) != names:
            out.append("drawing must place every descriptor, and only those")
        check("top", self.top)
        check("bottom", self.bottom)
        check("appendages", self.appendages)
        check("limbs", [n for limb in self.limbs for n in limb])
        check("lay_edges", [n for edge in self.lay_edges for n in edge])
        check("grasp_parts", [n for group in self.grasp_parts.values() for n in group])
        check("descriptor_aliases", list(self.descriptor_aliases.values()))
        if not self.top or not self.bottom:
            out.append("top and bottom keypoints are both needed (they orient the garment's frame)")
        if not self.lay_edges:
            out.append("no lay_edges: flattening would have nothing to hold apart")
        for side in self.part_sides.values():
            if side not in ("top", "bottom", "left", "right"):
                out.append(f"part_sides maps to {side!r}; use top, bottom, left or right")
        return out
