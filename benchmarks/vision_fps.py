"""Frames per second of the vision pipeline at 1280 x 720 on one core.

One stereo frame = render both D405 images (LED on, dark scene, noise and blur on) +
ArUco detection in both + ``cv2.solvePnP`` (IPPE-square) per camera; the joint
refinement (fusion) is timed separately and added for the full-pipeline figure.
The process is pinned to one CPU and OpenCV to one thread. Two figures: wall-clock
frames per second, and frames per second of *CPU time* of this process
(``time.process_time``), which is what one dedicated core gives when other jobs share
the machine (wall-clock figures on a loaded machine count their time too).

    python benchmarks/vision_fps.py [--frames N] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import time

import cv2
import numpy as np

from oisi_verif.vision.camera import d405_rig
from oisi_verif.vision.detect import MarkerDetector
from oisi_verif.vision.fusion import CameraView, fuse, single_camera_estimate
from oisi_verif.vision.lighting import Lighting
from oisi_verif.vision.render import Renderer
from oisi_verif.vision.scene import MarkerSpec, Module, Scene
from oisi_verif.vision.sensor import SensorParams
from oisi_verif.vision.transforms import make_T, rot_x, rot_y


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=60, help="stereo frames per distance")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    cv2.setNumThreads(1)

    rig = d405_rig()
    renderer = Renderer(SensorParams())
    detector = MarkerDetector()
    marker = MarkerSpec()
    markers = {marker.marker_id: marker}
    rng = np.random.default_rng(0)
    rows = []
    for d in (0.15, 0.3, 0.5):
        t_render = t_detect = t_pnp = t_fuse = 0.0
        cpu0, wall0 = time.process_time(), time.perf_counter()
        for k in range(args.frames):
            T_E_W = np.eye(4)
            T_G_W = make_T(
                rot_x(np.pi) @ rot_y(np.radians(10.0 * np.sin(k))), [0.01 * np.cos(k), 0.0, d]
            )
            scene = Scene((Module("m", T_G_W, (marker,)),), Lighting())
            views = []
            for cam in rig:
                t0 = time.perf_counter()
                img = renderer.render(cam, T_E_W, scene, rng)
                t1 = time.perf_counter()
                dets = tuple(detector.detect(img.image))
                t2 = time.perf_counter()
                view = CameraView(cam, cam.T_C_W(T_E_W), dets)
                single_camera_estimate(view, markers, T_E_W)
                t3 = time.perf_counter()
                views.append(view)
                t_render += t1 - t0
                t_detect += t2 - t1
                t_pnp += t3 - t2
            t0 = time.perf_counter()
            fuse(views, markers, T_E_W)
            t_fuse += time.perf_counter() - t0
        cpu = time.process_time() - cpu0
        wall = time.perf_counter() - wall0
        n = args.frames
        base = (t_render + t_detect + t_pnp) / n
        rows.append(
            dict(
                distance_m=d,
                render_ms=1e3 * t_render / n,
                detect_ms=1e3 * t_detect / n,
                pnp_ms=1e3 * t_pnp / n,
                fusion_ms=1e3 * t_fuse / n,
                fps_render_detect_pnp=1.0 / base,
                fps_with_fusion=1.0 / (base + t_fuse / n),
                fps_with_fusion_cpu_time=n / cpu,
                cpu_share=cpu / wall,
            )
        )
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print("stereo frames at 1280x720, one core, OpenCV", cv2.__version__)
        print(
            f"{'d [m]':>6}{'render':>9}{'detect':>9}{'PnP':>8}{'fusion':>9}"
            f"{'fps r+d+PnP':>13}{'fps +fusion':>13}{'fps CPU time':>14}{'CPU share':>11}"
        )
        for r in rows:
            print(
                f"{r['distance_m']:>6.2f}{r['render_ms']:>9.2f}{r['detect_ms']:>9.2f}"
                f"{r['pnp_ms']:>8.2f}{r['fusion_ms']:>9.2f}{r['fps_render_detect_pnp']:>13.1f}"
                f"{r['fps_with_fusion']:>13.1f}{r['fps_with_fusion_cpu_time']:>14.1f}"
                f"{r['cpu_share']:>11.2f}"
            )
        print(
            "(times in ms per stereo frame, wall clock; 'fps CPU time' counts only this "
            "process's CPU time, for the whole pipeline with fusion)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
