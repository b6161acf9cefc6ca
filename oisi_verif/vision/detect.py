"""ArUco marker detection with sub-pixel corner refinement (OpenCV 4.7+/5.x API)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .scene import aruco_dictionary

__all__ = ["Detection", "MarkerDetector"]


@dataclass(frozen=True)
class Detection:
    """One detected marker: its id and corners ``(4, 2)`` [px] in detector order
    (top-left, top-right, bottom-right, bottom-left of the marker image), OpenCV's
    pixel-centre convention."""

    marker_id: int
    corners: np.ndarray


class MarkerDetector:
    """``cv2.aruco.ArucoDetector`` with ``CORNER_REFINE_SUBPIX``.

    Settings (OpenCV's defaults in brackets) and why:

    - ``min_accuracy`` 0.01 px (0.1) and ``max_iterations`` 50 (30): OpenCV's default
      stops refining at 0.1 px, coarser than the few hundredths of a pixel a
      sub-millimetre pose at 0.15 m needs.
    - the ``cornerSubPix`` half-window stays at OpenCV's ``min(5 px, 0.3 cell)``.
      A larger one (``min(10 px, 0.5 cell)``) lowers the inward bias of the refinement on
      a sharp corner at 0.3-0.5 m (noise-free single-camera range error at 0.3 m: 0.40
      instead of 0.67 mm) but, because the cell size is an *average* over the marker,
      it reaches the inner edge of the border on an oblique view (30 deg tilt seen by
      the far camera at 0.1-0.2 m) and then the corner is off by several pixels; the
      default window is the robust choice.
    """

    def __init__(
        self,
        dictionary: str = "DICT_4X4_50",
        *,
        win_size: int = 5,
        relative_win_size: float = 0.3,
        max_iterations: int = 50,
        min_accuracy: float = 0.01,
    ):
        self.dictionary_name = dictionary
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        params.cornerRefinementWinSize = int(win_size)
        params.relativeCornerRefinmentWinSize = float(relative_win_size)
        params.cornerRefinementMaxIterations = int(max_iterations)
        params.cornerRefinementMinAccuracy = float(min_accuracy)
        self._detector = cv2.aruco.ArucoDetector(aruco_dictionary(dictionary), params)

    def detect(self, image: np.ndarray) -> list[Detection]:
        """Markers found in a grey uint8 image (empty list when none)."""
        corners, ids, _rejected = self._detector.detectMarkers(image)
        if ids is None:
            return []
        return [
            Detection(int(i), np.asarray(c, dtype=np.float64).reshape(4, 2))
            for i, c in zip(ids.ravel(), corners)
        ]
