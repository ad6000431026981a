"""The default kitchen's layout: footprints disjoint, everything within the arm's reach."""

from __future__ import annotations

import itertools
import math

from domains.cooking.kitchen import DEFAULT_KITCHEN
from verify.motion.scene import DEFAULT_PACKAGE

REACH = (0.17, 0.75)


def _footprints():
    for obj in DEFAULT_KITCHEN.objects:
        yield obj.name, obj.pose[:2], obj.size[:2]
    for k, slot in enumerate(DEFAULT_KITCHEN.pantry_slots):
        yield f"slot {k}", slot[:2], DEFAULT_PACKAGE[:2]


def test_footprints_do_not_overlap():
    overlaps = []
    for (a, pa, sa), (b, pb, sb) in itertools.combinations(_footprints(), 2):
        if all(abs(pa[i] - pb[i]) < (sa[i] + sb[i]) / 2 - 1e-9 for i in range(2)):
            overlaps.append((a, b))
    assert overlaps == []


def test_every_centre_within_reach():
    far = [(n, round(math.hypot(*p), 3)) for n, p, _ in _footprints()
           if not REACH[0] <= math.hypot(*p) <= REACH[1]]
    assert far == []
