"""The scene frames that /tf carries, checked against MuJoCo's own state (no ROS)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from lexpol.catalogue import load_catalogue
from lexpol.envs import make_single_env
from lexpol.episodes import EpisodeRunner
from lexpol.frames import (
    WXYZ_TASKS,
    XYZW_TASKS,
    camera_intrinsics,
    object_quaternion,
    scene_frames,
)


def _quat(xmat) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(xmat, np.float64).ravel())
    return q  # w, x, y, z


# Each of the three kinds and the two-object tasks; the slow test takes all 50.
SAMPLE = ["reach-v3", "push-v3", "drawer-open-v3", "window-open-v3", "peg-insert-side-v3",
          "hammer-v3", "stick-pull-v3", "coffee-button-v3", "basketball-v3", "handle-pull-v3"]


def test_sampled_tasks_report_their_object_quaternion_in_the_order_the_table_says():
    _check_quaternion_order(SAMPLE)


@pytest.mark.slow
def test_each_mt50_task_reports_its_object_quaternion_in_the_order_the_table_says():
    tasks = load_catalogue().benchmark("MT50")
    assert len(tasks) == 50 and set(tasks) >= XYZW_TASKS | WXYZ_TASKS
    _check_quaternion_order(tasks)


def _check_quaternion_order(tasks) -> None:
    """For a task said to be x, y, z, w, some body, geom or site of the scene has that
    orientation in that order; for w, x, y, z, some body's MuJoCo quaternion is it; the rest
    report zeros (or MuJoCo's identity, coffee-button)."""
    for task in tasks:
        env = make_single_env(task, seed=0)
        obs, _ = env.reset(seed=0)
        q = obs[7:11].astype(np.float64)
        m, d = env.unwrapped.model, env.unwrapped.data
        if task in XYZW_TASKS:
            mats = [d.xmat[i] for i in range(m.nbody)] + [d.geom_xmat[i] for i in range(m.ngeom)]
            mats += [d.site_xmat[i] for i in range(m.nsite)]
            candidates = [np.roll(_quat(x), -1) for x in mats]
        elif task in WXYZ_TASKS:
            candidates = [d.xquat[i] for i in range(m.nbody)]
        else:
            candidates = [np.zeros(4)]
        assert any(np.allclose(c, q, atol=1e-4) or np.allclose(-c, q, atol=1e-4)
                   for c in candidates), (task, q)
        env.close()


def test_scene_frames_read_the_observation():
    env = make_single_env("hammer-v3", seed=0)  # two objects: the hammer and the nail
    obs, _ = env.reset(seed=0)
    env.close()
    frames = {f.child: f for f in scene_frames("hammer-v3", obs)}
    assert list(frames) == ["hand", "object", "object_2", "goal"]
    assert np.allclose(frames["hand"].translation, obs[0:3])
    assert np.allclose(frames["object_2"].translation, obs[11:14])
    assert np.allclose(frames["goal"].translation, obs[36:39])
    assert np.allclose(frames["object"].rotation, np.roll(obs[7:11], -1), atol=1e-6)
    for f in frames.values():
        assert f.parent == "world" and abs(np.linalg.norm(f.rotation) - 1) < 1e-6
    one_object = np.r_[np.ones(11), np.zeros(7), np.ones(21)]  # [11:18] zero: no second object
    assert "object_2" not in {f.child for f in scene_frames("reach-v3", one_object)}
    assert np.allclose(object_quaternion("window-open-v3", np.zeros(4)), [0, 0, 0, 1])
    agent = scene_frames("tmaze-blue", np.array([0.2, -0.5, 1.0]))[0]
    assert agent.child == "agent" and np.allclose(agent.translation, [0.2, -0.5, 0.0])


def test_the_optical_frame_looks_where_the_mujoco_camera_looks():
    """camera_optical's +z is MuJoCo's viewing direction (the camera's -z), its +y is image
    down (the camera's -y); a point on the view axis projects to the image centre."""
    runner = EpisodeRunner("reach-v3", render=True, camera="corner", width=96, height=64)
    try:
        runner.reset()
        data, model = runner.env.unwrapped.data, runner.env.unwrapped.model
        cam = model.camera("corner").id
        xmat = data.cam_xmat[cam].reshape(3, 3)
        world_cam, cam_optical = runner.camera_frames()
        assert (world_cam.parent, world_cam.child, cam_optical.parent) == \
            ("world", "camera", "camera")
        rot = Rotation.from_quat(world_cam.rotation) * Rotation.from_quat(cam_optical.rotation)
        assert np.allclose(rot.apply([0, 0, 1]), -xmat[:, 2], atol=1e-6)
        assert np.allclose(rot.apply([0, 1, 0]), -xmat[:, 1], atol=1e-6)
        assert np.allclose(world_cam.translation, data.cam_xpos[cam])
        fx, fy, cx, cy = runner.camera_intrinsics()
        assert (cx, cy) == (48.0, 32.0) and fx == fy
        assert (fx, fy, cx, cy) == camera_intrinsics(model.cam_fovy[cam], 96, 64)
        # MuJoCo's own picture: the object's pixels centre where the frames and intrinsics
        # project its centre, and the published image is that picture the same way up
        geom = model.geom("objGeom").id
        renderer = mujoco.Renderer(model, 64, 96)
        renderer.update_scene(data, camera="corner")
        rgb = renderer.render()
        renderer.enable_segmentation_rendering()
        renderer.update_scene(data, camera="corner")
        rows, cols = np.nonzero(renderer.render()[..., 0] == geom)
        renderer.close()
        assert len(rows) > 3
        p = rot.inv().apply(data.geom_xpos[geom] - world_cam.translation)  # optical frame
        u, v = fx * p[0] / p[2] + cx, fy * p[1] / p[2] + cy
        assert p[2] > 0  # in front of the camera
        assert abs(u - (cols.mean() + 0.5)) < 1.5 and abs(v - (rows.mean() + 0.5)) < 1.5
        published = runner.render().astype(float)
        assert np.abs(published - rgb).mean() < np.abs(published - rgb[::-1]).mean()
    finally:
        runner.close()
