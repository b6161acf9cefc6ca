"""Renderer conventions, detection, PnP, the chain of eq (5) and the fusion."""

import numpy as np
import pytest

from oisi_verif.vision.camera import Camera, d405_intrinsics, d405_rig
from oisi_verif.vision.detect import MarkerDetector
from oisi_verif.vision.fusion import CameraView, Detection, fuse, single_camera_estimate
from oisi_verif.vision.lighting import Lighting
from oisi_verif.vision.pipeline import VisionSystem
from oisi_verif.vision.render import Renderer
from oisi_verif.vision.scene import MarkerSpec, Module, Scene
from oisi_verif.vision.sensor import SensorParams
from oisi_verif.vision.transforms import make_T, rot_x, rot_y, rot_z, rotation_angle, rotvec_to_R

CLEAN = SensorParams(noise=False, blur=False)


def _facing(d, dx=0.0, dy=0.0, tilt_deg=0.0):
    """``T_G^E``: module at distance d facing the end effector, tilted about its y."""
    return make_T(rot_x(np.pi) @ rot_y(np.radians(tilt_deg)), [dx, dy, d])


def _arm_pose(seed=0):
    rng = np.random.default_rng(seed)
    return make_T(rotvec_to_R(rng.normal(0, 0.6, 3)), rng.uniform(-0.5, 0.5, 3))


def test_rendered_edge_sits_on_the_projected_edge_to_a_few_hundredths_of_a_pixel():
    """Half-pixel convention: the 50 % crossing of the black border's left edge along an
    image row is where the projection of the marker's edge falls (an error of the
    convention would show as 0.5 px)."""
    cam = Camera("C", d405_intrinsics(), np.eye(4))
    scene = Scene((Module("m", _facing(0.2)),), Lighting(led_on=False, ambient_lux=300.0))
    img = Renderer(
        SensorParams(noise=False, blur=False, auto_exposure=False, exposure_s=0.02)
    ).render(cam, np.eye(4), scene, None)
    mk = MarkerSpec()
    T_M_C = _facing(0.2)
    corners = cam.intrinsics.project(mk.object_corners() @ T_M_C[:3, :3].T + T_M_C[:3, 3])
    x_edge = corners[0, 0]  # left edge of the black square
    row = int(round((corners[0, 1] + corners[3, 1]) / 2))
    prof = img.image[row].astype(float)
    x0 = int(np.floor(x_edge))
    white = prof[x0 - 4]
    black = prof[x0 + 4]
    half = (white + black) / 2
    k = next(i for i in range(x0 - 3, x0 + 4) if prof[i] <= half < prof[i - 1])
    crossing = (k - 1) + (prof[k - 1] - half) / (prof[k - 1] - prof[k])
    assert white > 100 and black < 20
    assert crossing == pytest.approx(x_edge, abs=0.05)


def test_only_the_marker_region_receives_light():
    rig = d405_rig()
    scene = Scene((Module("m", _facing(0.3)),), Lighting())
    img = Renderer(CLEAN).render(rig.cameras[0], np.eye(4), scene, None)
    x0, y0, x1, y1 = img.roi
    assert (x1 - x0) < 200 and (y1 - y0) < 200
    outside = img.image.copy()
    outside[y0:y1, x0:x1] = 0
    assert outside.max() == 0 and img.image[y0:y1, x0:x1].max() > 150


def test_noise_and_blur_off_give_under_0_1_mm_at_0_15_m():
    """Conventions end to end (render -> detect -> PnP -> eq 5 -> fusion), non-trivial
    arm pose, marker straight ahead and tilted."""
    vs = VisionSystem(sensor=CLEAN)
    for k, (dx, tilt) in enumerate([(0.0, 0.0), (0.02, 15.0), (-0.02, -20.0)]):
        T_E_W = _arm_pose(k)
        T_G_W = T_E_W @ _facing(0.15, dx=dx, tilt_deg=tilt)
        fr = vs.observe(T_E_W, Scene((Module("m", T_G_W),), Lighting()), "m", None)
        assert fr.valid and fr.fused.n_cameras == 2
        err = np.linalg.norm(fr.fused.T_G_W[:3, 3] - T_G_W[:3, 3])
        assert err < 0.1e-3, f"case {k}: {err * 1e3:.3f} mm"
        assert rotation_angle(fr.fused.T_G_W[:3, :3], T_G_W[:3, :3]) < np.radians(0.2)
        # each camera alone is within 0.3 mm here (its range is biased by the corner
        # refinement, see fusion.py); a half-pixel convention error would give ~1 mm
        for s in fr.single:
            assert np.linalg.norm(s.T_G_W[:3, 3] - T_G_W[:3, 3]) < 0.3e-3


@pytest.mark.parametrize("d", [0.15, 0.3])
def test_detected_corners_have_no_common_shift(d):
    """A fronto-parallel marker off the optical axis images as a true square; the mean of
    its four corner errors (a shift of the whole marker) is far below the 0.5 px a wrong
    pixel convention would give. (On oblique views the sub-pixel refinement itself
    shifts the corners by up to ~0.1 px; that is the detector, not the renderer.)"""
    cam = Camera("C", d405_intrinsics(), np.eye(4))
    T_G_W = make_T(rot_x(np.pi), [0.013, -0.007, d])
    img = Renderer(CLEAN).render(cam, np.eye(4), Scene((Module("m", T_G_W),), Lighting()), None)
    det = MarkerDetector().detect(img.image)
    assert [x.marker_id for x in det] == [0]
    truth = cam.intrinsics.project(MarkerSpec().object_corners() @ T_G_W[:3, :3].T + T_G_W[:3, 3])
    shift = np.mean(det[0].corners - truth, axis=0)
    assert np.all(np.abs(shift) < 0.1), shift
    assert np.max(np.linalg.norm(det[0].corners - truth, axis=1)) < 0.3


def test_render_matches_a_brute_force_supersampled_render():
    """The same scene rendered at 4x resolution and box-filtered down (pixel centre
    ``x`` of the fine grid is ``(x + 0.5) / 4 - 0.5`` of the coarse one) agrees with the
    direct render to a few digital numbers: the texture sampling is area sampling and
    the half-pixel bookkeeping of both routes is the same."""
    import cv2

    from oisi_verif.vision.camera import Intrinsics

    S = 4
    i = d405_intrinsics()
    fine = Intrinsics(
        i.width * S,
        i.height * S,
        i.fx * S,
        i.fy * S,
        (i.cx + 0.5) * S - 0.5,
        (i.cy + 0.5) * S - 0.5,
    )
    T_C_E = d405_rig().cameras[0].T_C_E
    scene = Scene((Module("m", _facing(0.3, dx=0.02, tilt_deg=20.0)),), Lighting())
    r = Renderer(SensorParams(noise=False, blur=False, auto_exposure=False, exposure_s=0.01))
    a = r.render(Camera("C", i, T_C_E), np.eye(4), scene, None).image
    b = r.render(Camera("F", fine, T_C_E), np.eye(4), scene, None).image
    b = cv2.resize(b, (i.width, i.height), interpolation=cv2.INTER_AREA)
    assert a.max() > 100 and a.max() < 255  # lit, not saturated
    diff = np.abs(a.astype(int) - b)
    # bilinear ramps are one texture pixel wide, not exactly one image pixel under a
    # 20 deg tilt: edge pixels differ by a few percent of the contrast, symmetrically
    assert diff.max() <= 10 and diff.mean() < 0.05
    # the intensity centroid (where a half-pixel error would show as 0.5 px) agrees
    ys, xs = np.mgrid[0 : i.height, 0 : i.width]
    ca = np.array([(xs * a).sum(), (ys * a).sum()]) / a.sum()
    cb = np.array([(xs * b).sum(), (ys * b).sum()]) / b.sum()
    assert np.all(np.abs(ca - cb) < 0.05), (ca, cb)
    assert a.sum() / b.sum() == pytest.approx(1.0, abs=2e-3)


def test_eq5_chain_recovers_the_module_pose_from_exact_corners_with_an_offset_marker():
    rig = d405_rig()
    T_M_G = make_T(rot_z(0.3), [0.06, -0.02, 0.0])  # marker beside the interface
    mk = MarkerSpec(marker_id=3, size=0.03, T_M_G=T_M_G)
    T_E_W = _arm_pose(5)
    T_G_W = T_E_W @ _facing(0.2, dx=-0.05, tilt_deg=10.0)
    views = []
    for cam in rig:
        T_M_C = cam.T_W_C(T_E_W) @ T_G_W @ T_M_G
        uv = cam.intrinsics.project(mk.object_corners() @ T_M_C[:3, :3].T + T_M_C[:3, 3])
        views.append(CameraView(cam, cam.T_C_W(T_E_W), (Detection(3, uv),)))
    for v in views:
        est = single_camera_estimate(v, {3: mk}, T_E_W)
        assert np.allclose(est.T_G_W, T_G_W, atol=1e-8)
    fused = fuse(views, {3: mk}, T_E_W)
    assert np.allclose(fused.T_G_W, T_G_W, atol=1e-8) and fused.rms_px < 1e-6
    assert fused.scale == pytest.approx(1.0, abs=1e-9)


def test_fusion_estimates_a_marker_printed_smaller_than_nominal():
    """Apparent-scale unknown: a marker printed at 98 % of its nominal size is seen
    correctly by the stereo fit, while each single camera puts it 2 % too far."""
    rig = d405_rig()
    mk_nominal = MarkerSpec()
    mk_printed = MarkerSpec(size=0.98 * mk_nominal.size)
    T_E_W = _arm_pose(2)
    T_G_W = T_E_W @ _facing(0.3, tilt_deg=10.0)
    views = []
    for cam in rig:
        T_M_C = cam.T_W_C(T_E_W) @ T_G_W
        uv = cam.intrinsics.project(mk_printed.object_corners() @ T_M_C[:3, :3].T + T_M_C[:3, 3])
        views.append(CameraView(cam, cam.T_C_W(T_E_W), (Detection(0, uv),)))
    fused = fuse(views, {0: mk_nominal}, T_E_W)
    assert fused.scale == pytest.approx(0.98, abs=1e-6)
    assert np.linalg.norm(fused.T_G_W[:3, 3] - T_G_W[:3, 3]) < 1e-6
    single = single_camera_estimate(views[0], {0: mk_nominal}, T_E_W)
    assert np.linalg.norm(single.T_G_W[:3, 3] - T_G_W[:3, 3]) > 4e-3


def test_distorted_camera_renders_and_estimates_consistently():
    intr = d405_intrinsics(dist=(-0.06, 0.03, 0.0005, -0.0003, 0.0))
    rig = d405_rig(intrinsics=intr)
    vs = VisionSystem(rig, CLEAN)
    T_G_W = _facing(0.2, dx=0.03, tilt_deg=10.0)
    fr = vs.observe(np.eye(4), Scene((Module("m", T_G_W),), Lighting()), "m", None)
    assert fr.valid
    assert np.linalg.norm(fr.fused.T_G_W[:3, 3] - T_G_W[:3, 3]) < 0.1e-3


def test_dark_scene_with_led_off_fails_gracefully():
    vs = VisionSystem()
    T_G_W = _facing(0.2)
    fr = vs.observe(
        np.eye(4),
        Scene((Module("m", T_G_W),), Lighting(led_on=False, ambient_lux=0.0)),
        "m",
        np.random.default_rng(0),
        keep_images=True,
    )
    assert fr.valid is False and fr.fused is None and fr.detected == (False, False)
    # the camera ran to its longest exposure and highest gain and saw only noise
    assert fr.images[0].exposure.gain == SensorParams().gain_max
    assert fr.images[0].image.mean() < 2.0


def test_led_on_in_the_dark_and_ambient_light_without_led_both_work():
    vs = VisionSystem()
    T_G_W = _facing(0.3)
    for light in (
        Lighting(led_on=True, ambient_lux=0.0),
        Lighting(led_on=False, ambient_lux=200.0),
    ):
        fr = vs.observe(
            np.eye(4), Scene((Module("m", T_G_W),), light), "m", np.random.default_rng(1)
        )
        assert fr.valid
        assert np.linalg.norm(fr.fused.T_G_W[:3, 3] - T_G_W[:3, 3]) < 1e-3


def test_marker_outside_both_fields_of_view_is_not_valid():
    vs = VisionSystem()
    fr = vs.observe(
        np.eye(4),
        Scene((Module("m", _facing(0.1, dy=0.12)),), Lighting()),
        "m",
        np.random.default_rng(0),
    )
    assert not fr.valid and fr.fused is None


def test_unknown_dictionary_is_a_config_error():
    from oisi_verif.errors import ConfigError

    with pytest.raises(ConfigError, match="DICT_9X9"):
        MarkerSpec(dictionary="DICT_9X9_1")


@pytest.mark.parametrize("dist", [(0.0,) * 5, (-0.06, 0.03, 0.0005, -0.0003, 0.001)])
def test_refinement_jacobian_matches_finite_differences(dist):
    from oisi_verif.vision import fusion as F

    rig = d405_rig(intrinsics=d405_intrinsics(dist=dist))
    T_G_W = make_T(rot_x(np.pi) @ rot_y(0.3), [0.02, 0.01, 0.3])
    rng = np.random.default_rng(1)
    views = [
        CameraView(c, c.T_C_W(np.eye(4)), (Detection(0, rng.uniform(300, 700, (4, 2))),))
        for c in rig
    ]
    data = F._points(views, {0: MarkerSpec()})
    r, J = F._residuals_jacobian(T_G_W, data, 0.99, with_scale=True)
    eps = 1e-7
    Jn = np.empty_like(J)
    for k in range(7):
        d = np.zeros(7)
        d[k] = eps
        T2 = make_T(rotvec_to_R(d[:3]) @ T_G_W[:3, :3], T_G_W[:3, 3] + d[3:6])
        Jn[:, k] = (F._residuals(T2, data, 0.99 + d[6]) - r) / eps
    assert np.abs(J - Jn).max() < 1e-5 * np.abs(J).max()
