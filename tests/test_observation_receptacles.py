"""The detector's input: known receptacles read as bare table where no cloth lies on them."""

from __future__ import annotations

import numpy as np


def test_the_detector_sees_a_bare_table_where_the_box_stands_and_nothing_lies_on_it():
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.observation import without_receptacles
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import rigid_depth

    camera, spec = Camera.top_down(), default_tasks()["place-tshirt"].task.scene
    empty = np.asarray(rigid_depth(camera, spec), dtype=float)
    box = empty < camera.camera_height - 1e-6
    assert box.any()
    depth = empty.copy()
    rows, cols = np.nonzero(box)
    cloth = (rows[: len(rows) // 4], cols[: len(cols) // 4])  # cloth lies on part of the box ...
    depth[cloth] -= 0.005
    seen = without_receptacles(depth, camera, spec)
    assert np.allclose(seen[cloth], depth[cloth])  # ... and stays
    bare = box.copy()
    bare[cloth] = False
    assert np.allclose(seen[bare], camera.camera_height)  # the rest of the box reads as table
    assert np.array_equal(seen[~box], depth[~box])
    assert without_receptacles(depth, camera, default_tasks()["fold-towel"].task.scene) is depth
