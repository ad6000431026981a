"""The default kitchen: every container, tool and appliance the robot can use, with its pose.

Poses are in metres in the robot's frame: the UR5e base stands at the origin on the table
top (z = 0 is the table surface), the arm faces +x. Every object lies within the arm's reach
(0.25 m to 0.75 m from the base axis). `pose` is the centre of the object's footprint on the
table; `size` its bounding box (dx, dy, dz). Raw-ingredient packages (jar, bottle, bag, ...)
are not fixed objects: a recipe names them, and the scene puts each one in a pantry slot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from domains.errors import UnknownNameError
from domains.kinds import APPLIANCE, CONTAINER, HEAT_SOURCE_CATEGORIES, TOOL

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class KitchenObject:
    name: str
    kind: str
    category: str
    pose: Vec3
    size: Vec3

    @property
    def is_heat_source(self) -> bool:
        return self.category in HEAT_SOURCE_CATEGORIES


@dataclass(frozen=True)
class Kitchen:
    objects: tuple[KitchenObject, ...]
    pantry_slots: tuple[Vec3, ...]

    def __post_init__(self) -> None:
        names = [o.name for o in self.objects]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"kitchen objects named twice: {duplicates}")

    def get(self, name: str) -> KitchenObject:
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise UnknownNameError(f"no kitchen object named {name!r}")

    def __contains__(self, name: object) -> bool:
        return any(o.name == name for o in self.objects)

    def names(self, kind: str | None = None) -> tuple[str, ...]:
        return tuple(o.name for o in self.objects if kind is None or o.kind == kind)


def _obj(name: str, kind: str, category: str, x: float, y: float, size: Vec3) -> KitchenObject:
    return KitchenObject(name, kind, category, (x, y, 0.0), size)


# Laid out around the base within reach (0.25 m to 0.75 m from its axis), footprints
# disjoint: prep area in front, bowls and pots to the left, plates and trays to the right,
# flat tools near the base, the pantry in two arcs behind the arm. The stove has room for
# two pans side by side and the oven for the baking pan, with the switch (the edge nearest
# the base) clear of both; a rim grasp's fingers clear the neighbouring bowls. The blender
# stands in front, beyond the plate, its front (toward the base) free: its switch is low on
# that face, the open fingers lying across it need 8 cm either side (between the oven and
# the microwave they clipped the oven), and nearer the base the arm must fold so tightly to
# press it that the wrist runs into its joint limit. The mug it displaced stands behind the
# arm, in the open by the pantry: between the oven and the microwave no pan tips over it.
DEFAULT_KITCHEN = Kitchen(
    objects=(
        _obj("cutting board", CONTAINER, "board", 0.45, 0.00, (0.26, 0.18, 0.02)),
        _obj("mixing bowl", CONTAINER, "bowl", 0.48, 0.22, (0.18, 0.18, 0.10)),
        _obj("large bowl", CONTAINER, "bowl", 0.24, 0.39, (0.18, 0.18, 0.11)),
        _obj("small bowl", CONTAINER, "bowl", 0.68, 0.00, (0.12, 0.12, 0.06)),
        _obj("salad bowl", CONTAINER, "bowl", 0.60, 0.42, (0.20, 0.20, 0.10)),
        _obj("measuring cup", CONTAINER, "cup", 0.66, 0.22, (0.09, 0.09, 0.10)),
        _obj("glass", CONTAINER, "cup", 0.66, -0.14, (0.07, 0.07, 0.12)),
        _obj("mug", CONTAINER, "cup", -0.20, -0.25, (0.08, 0.08, 0.10)),
        _obj("plate", CONTAINER, "plate", 0.38, -0.30, (0.22, 0.22, 0.02)),
        _obj("serving plate", CONTAINER, "plate", 0.12, -0.40, (0.24, 0.24, 0.02)),
        _obj("frying pan", CONTAINER, "pan", 0.17, 0.66, (0.22, 0.22, 0.05)),
        _obj("saucepan", CONTAINER, "pot", -0.50, 0.55, (0.16, 0.16, 0.10)),
        _obj("pot", CONTAINER, "pot", 0.39, 0.62, (0.18, 0.18, 0.14)),
        _obj("baking pan", CONTAINER, "tray", 0.45, -0.52, (0.24, 0.18, 0.05)),
        _obj("baking dish", CONTAINER, "tray", 0.65, -0.35, (0.16, 0.12, 0.06)),
        _obj("stove", APPLIANCE, "stove", -0.18, 0.52, (0.46, 0.36, 0.04)),
        _obj("oven", APPLIANCE, "oven", -0.10, -0.70, (0.34, 0.34, 0.20)),
        _obj("toaster", APPLIANCE, "toaster", -0.30, -0.45, (0.20, 0.12, 0.16)),
        _obj("microwave", APPLIANCE, "microwave", 0.24, -0.68, (0.16, 0.16, 0.05)),
        _obj("blender", APPLIANCE, "blender", 0.55, -0.24, (0.08, 0.08, 0.16)),
        _obj("knife", TOOL, "knife", 0.27, 0.14, (0.22, 0.03, 0.02)),
        _obj("bread knife", TOOL, "knife", 0.30, -0.12, (0.24, 0.03, 0.02)),
        _obj("spoon", TOOL, "spoon", 0.28, 0.225, (0.16, 0.04, 0.02)),
        _obj("ladle", TOOL, "spoon", 0.09, 0.25, (0.20, 0.06, 0.04)),
        _obj("whisk", TOOL, "whisk", -0.22, 0.20, (0.20, 0.06, 0.06)),
        _obj("spatula", TOOL, "spatula", 0.13, -0.22, (0.22, 0.06, 0.02)),
        _obj("grater", TOOL, "grater", -0.32, -0.05, (0.10, 0.06, 0.03)),  # a flat grater
        _obj("peeler", TOOL, "peeler", 0.18, 0.06, (0.14, 0.03, 0.02)),
        _obj("fork", TOOL, "fork", 0.20, -0.02, (0.16, 0.03, 0.02)),
    ),
    # Where raw-ingredient packages stand, in the order a recipe first names them: five on
    # an inner arc (0.45 m) and seven on an outer one (0.62 m), behind the arm; fingers
    # close radially, so neighbours along an arc stay clear of them.
    pantry_slots=tuple(
        (round(r * math.cos(math.radians(a)), 3), round(r * math.sin(math.radians(a)), 3), 0.0)
        for r, angles in ((0.45, (150, 165, 180, 195, 210)),
                          (0.62, (150, 162, 174, 186, 198, 210, 222)))
        for a in angles
    ),
)
