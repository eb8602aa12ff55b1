"""The generated benchmark suite of issue #17: ``generate_suite(seed, per_class)``.

Eight task classes, each a variation of a paper task (Sec. VI) or of its environment, with
random sizes and objects (rectangles, squares, right triangles, regular hexagons, L, T and
hourglass shapes; the non-convex ones as simple polygons). All randomness comes from one
``numpy.random.default_rng(seed)``; the same seed gives the same tasks, byte for byte once
written (``vimiqp.suite.writer``). Lengths are metres, orientations degrees; the objects
weigh 0.1 kg, the fingers are the paper's two with 10 N each, friction is the paper's
(finger 0.1, environment 0.1, table 0.3) and the planner block is the paper tasks' (7 slices
over [-90, 90] degrees, dt 0.1 s, 12 McCormick pieces).

Every start and goal rests on a facet of the object's convex hull over which the centre of
mass stands (``shapes.resting_facets``: at least 10 % of the facet from either end), in
sagittal worlds on a floor, a step, a slot's sill or a hole's bottom, so it is at rest
without help; traversal poses lie free on the table. Why a solution is known to exist, by
class; this is a construction argument, not a proof that the planner finds it:

- ``push-floor`` (sagittal; every kind): the same resting pose 0.25-0.6 m along a flat floor
  with a ceiling at least 0.2 m above the object's circumscribed disc. The straight slide is
  collision-free, and it takes a horizontal push of mu_env m g = 0.1 N, against 10 N per
  finger. The paper's block pivot (Fig. 7a) moves farther and also turns.
- ``pivot-corner`` (sagittal; kinds with two neighbouring resting facets within 90 degrees:
  not the T, whose bar side is too short to rest on unless the stem is light, so that its
  only one-corner tip mostly starts balanced on the stem's end): tip about the hull corner
  the two facets share, as the block pivot does (it is this motion for a square). The disc swept by
  the object about that corner clears the walls and the ceiling by 0.1-0.3 m, so the pure
  rotation about the corner is collision-free.
- ``lift-step`` (sagittal; kinds with two parallel faces to squeeze, or, for the
  hourglass, inner faces that a squeeze pushes up: not the right triangle, which two
  point fingers with mu 0.1 cannot squeeze): from the floor onto a step 0.1-0.3 m high,
  about half of them turned onto another resting facet. Above the step there is room for
  the object's circumscribed disc (plus 0.05 m all round), so lifting the object as it
  stands above the step's height, carrying it over the edge, turning it above the step
  and setting it down is collision-free; a squeeze of two faces at most 10 N holds
  2 x 0.1 x 10 = 2 N against 0.98 N of weight, the lift of the peg task (Fig. 7c).
- ``insert-slot`` (sagittal; the same kinds as lift-step): the peg-in-wall task (Fig. 7c)
  with a slot 0.25-0.45 m up the right wall, 5-30 mm taller than the object in its inserted
  orientation (the paper's is 1 mm), and the object 60-85 % inside, more if its centre of
  mass would not then lie 15 % of its length inside (so that it rests on the sill; the peg
  is 75 % inside). The room in front of the wall holds the object's circumscribed disc, so
  it can turn there, rise to the sill and slide straight in; the lift is the peg's.
- ``pull-hole`` (sagittal; rectangles, squares, hexagons, L and hourglass shapes): the
  unpeg task (Fig. 8a) with a hole 20-70 mm wider than the object (the paper's: 60 mm)
  and 15-40 % of the object standing out of it, set down on the floor beside it, mostly
  on another resting facet. Straight up is collision-free, and then there is room for the
  circumscribed disc right of the hole and above the floor.
- ``gap-sagittal`` (rectangles, L, hourglass shapes, squares): the corridor (Fig. 7b) from
  floor to floor: the gap between the wedges' tips is 10-40 mm taller than the object turned
  onto its flattest resting facet (the paper's: 5 mm). The band between the tips is free at
  every x (the wedges slope away from it), and the object's circumscribed disc fits on
  either side of the wedges, so turn, rise to the band, cross and turn back is
  collision-free. At the gap the object is held by its two end faces, parallel for these
  kinds (squeeze as in the lift).
- ``gap-traversal`` (rectangles, right triangles, L, T, hourglass shapes): the same gap on
  a table seen from above: only pushing against 0.3 m g of table friction is needed.
- ``table-obstacles`` (traversal; every kind): one or two bars across the table block the
  straight way and leave a passage 0.06-0.15 m wider than the object's circumscribed disc
  (alternating sides), and a 20-40 mm slit at the wall, narrower than any object. The
  centre line of the passages keeps the disc clear of everything, so any orientation can
  be taken along it; the pushing is the traversal unpeg's (Fig. 8b).

What none of this shows: that two point fingers with mu 0.1 can always make the
transitions between these grasps (a finger under an object cannot get out as it lands,
docs/design.md), nor that 60 s suffice; the suite measures that.
"""

from __future__ import annotations

import argparse
import logging
from collections.abc import Sequence

import numpy as np

from vimiqp.suite.classes import CLASSES, GeneratedTask, build_task, shape_cycle
from vimiqp.suite.writer import write_suite

__all__ = ["CLASSES", "DEFAULT_PER_CLASS", "DEFAULT_SEED", "GeneratedTask", "generate_suite",
           "main"]

log = logging.getLogger(__name__)

DEFAULT_SEED = 0  # the seed of the committed scenarios/generated/
DEFAULT_PER_CLASS = 5  # 8 classes x 5 = 40 tasks


def generate_suite(seed: int, per_class: int) -> list[GeneratedTask]:
    """``per_class`` tasks of every class, class by class, from ``default_rng(seed)``.

    Each class draws from its own child generator (``SeedSequence.spawn``), so a change
    to one class leaves the tasks of the others as they were."""
    if per_class < 1:
        raise ValueError(f"per_class must be at least 1 (got {per_class})")
    children = np.random.SeedSequence(seed).spawn(len(CLASSES))
    tasks = []
    for task_class, child in zip(CLASSES, children, strict=True):
        rng = np.random.default_rng(child)
        for index, kind in enumerate(shape_cycle(task_class, rng, per_class)):
            tasks.append(build_task(task_class, index, kind, rng))
    return tasks


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m vimiqp.suite.generate --seed 0 --per-class 5 --out scenarios/generated``:
    write the suite's scenario files and README.md (logs what it wrote)."""
    parser = argparse.ArgumentParser(description="Write the generated benchmark suite.")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED)
    parser.add_argument("--per-class", type=int, default=DEFAULT_PER_CLASS)
    parser.add_argument("--out", default="scenarios/generated")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    paths = write_suite(generate_suite(args.seed, args.per_class), args.out, args.seed)
    log.info("wrote %d files to %s", len(paths), args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
