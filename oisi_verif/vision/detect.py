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

    - ``relative_win_size`` 0.5 (0.3): the half-window of ``cornerSubPix`` is at most
      half a marker cell; the nearest other edges (the inner side of the black border,
      the outer side of the white quiet zone) are one cell away, so they never enter the
      window, and the larger window averages more pixels. With the default the window at
      0.3-0.5 m is 3-4 px and the refinement's inward bias on a sharp corner is larger
      (measured on noise-free renders: 0.67 vs 0.40 mm single-camera range error at 0.3 m).
    - ``win_size`` 10 (5) px: the cap of that half-window.
    - ``min_accuracy`` 0.01 px (0.1) and ``max_iterations`` 50 (30): OpenCV's default
      stops refining at 0.1 px, coarser than the few hundredths of a pixel a
      sub-millimetre pose at 0.15 m needs.
    """

    def __init__(self, dictionary: str = "DICT_4X4_50", *, win_size: int = 10,
                 relative_win_size: float = 0.5, max_iterations: int = 50,
                 min_accuracy: float = 0.01):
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
        return [Detection(int(i), np.asarray(c, dtype=np.float64).reshape(4, 2))
                for i, c in zip(ids.ravel(), corners)]
