"""The scene: modules carrying ArUco markers at a known pose ``T_G^W``, and the light.

A marker is printed on a white label: the ArUco pattern (``n`` data bits + a one-bit
black border on each side, i.e. ``n + 2`` cells across, side ``size`` [m]) surrounded by
a white quiet zone of ``margin_cells`` cells, which the detector needs to find the black
border. Surfaces are Lambertian: black ink ``rho_black``, white paper ``rho_white``
(matte printing, *assumed* 0.05 and 0.85). Around the label nothing is rendered: the
module and the background are taken as black (a dark scene, and the bounding region of
the labels is all the renderer needs to draw).

Default marker (an assumption; the paper gives no size): ``DICT_4X4_50`` id 0, 40 mm,
at the centre of the module face (``T_M^G`` = identity). A 40 mm label fits beside the
95 mm passive interface on a payload face.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from ..errors import ConfigError
from .lighting import Lighting

__all__ = ["MarkerSpec", "Module", "Scene", "aruco_dictionary"]


def aruco_dictionary(name: str):
    """``cv2.aruco`` predefined dictionary by name (``"DICT_4X4_50"``)."""
    code = getattr(cv2.aruco, name, None) if name.startswith("DICT_") else None
    if not isinstance(code, int):
        raise ConfigError(
            f"unknown ArUco dictionary '{name}' (expected a cv2.aruco "
            "predefined name such as DICT_4X4_50)",
            field="dictionary",
        )
    return cv2.aruco.getPredefinedDictionary(code)


@dataclass(frozen=True)
class MarkerSpec:
    """One ArUco marker on a module.

    ``size`` [m]: side of the black square (the length given to PnP); ``T_M_G``: pose of
    the marker frame in the module frame.
    """

    marker_id: int = 0
    size: float = 0.04
    dictionary: str = "DICT_4X4_50"
    T_M_G: np.ndarray = field(default_factory=lambda: np.eye(4), repr=False)
    margin_cells: float = 1.0
    rho_black: float = 0.05
    rho_white: float = 0.85

    def __post_init__(self):
        if not self.size > 0.0:
            raise ConfigError(f"marker size must be > 0 m, got {self.size}", field="marker_size")
        d = aruco_dictionary(self.dictionary)
        n = d.bytesList.shape[0]
        if not 0 <= self.marker_id < n:
            raise ConfigError(
                f"marker id {self.marker_id} not in {self.dictionary} (0..{n - 1})",
                field="marker_id",
            )

    @property
    def cells(self) -> int:
        """Cells across the black square: data bits plus the one-cell border each side."""
        return int(aruco_dictionary(self.dictionary).markerSize) + 2

    @property
    def label_size(self) -> float:
        """Side [m] of the white label (marker + quiet zone)."""
        return self.size * (1.0 + 2.0 * self.margin_cells / self.cells)

    def object_corners(self) -> np.ndarray:
        """Corners of the black square in the marker frame, detector order (TL, TR, BR, BL)."""
        h = self.size / 2.0
        return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])

    def label_corners(self) -> np.ndarray:
        h = self.label_size / 2.0
        return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])

    def texture(self, cell_px: int) -> np.ndarray:
        """Reflectance image (float32) of the label with ``cell_px`` texture pixels a cell.

        Texture pixel ``(0, 0)`` is the top-left of the label; the marker's top-left corner
        ``(-L/2, +L/2)`` is at texture pixel edge ``margin_cells * cell_px``.
        """
        cell_px = max(1, int(cell_px))
        d = aruco_dictionary(self.dictionary)
        img = cv2.aruco.generateImageMarker(d, self.marker_id, self.cells * cell_px)
        m = int(round(self.margin_cells * cell_px))
        img = cv2.copyMakeBorder(img, m, m, m, m, cv2.BORDER_CONSTANT, value=255)
        lut = np.where(np.arange(256) >= 128, self.rho_white, self.rho_black).astype(np.float32)
        return lut[img]


@dataclass(frozen=True)
class Module:
    """A payload module at pose ``T_G_W`` carrying ``markers``."""

    name: str
    T_G_W: np.ndarray = field(repr=False)
    markers: tuple[MarkerSpec, ...] = (MarkerSpec(),)

    def T_M_W(self, marker: MarkerSpec) -> np.ndarray:
        return self.T_G_W @ marker.T_M_G


@dataclass(frozen=True)
class Scene:
    """Modules and lighting; the rest of the world is dark and empty."""

    modules: tuple[Module, ...]
    lighting: Lighting = Lighting()

    def module(self, name: str) -> Module:
        for m in self.modules:
            if m.name == name:
                return m
        raise KeyError(name)
