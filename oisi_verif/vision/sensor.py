"""Image sensor and optics of the D405 colour camera: exposure, defocus blur, shot and
read noise, 8-bit quantisation.

Radiometric chain for a Lambertian surface of reflectance ``rho`` under illuminance
``E`` [lx] (luminance ``L = rho E / pi``), imaged by a lens of f-number ``N`` with
transmission ``tau``; the image-plane illuminance is ``E_s = tau pi L cos^4(phi) / (4 N^2)
= tau rho E cos^4(phi) / (4 N^2)`` (``phi`` the field angle, natural vignetting), and a
pixel of area ``A`` collects during the exposure ``t``

    n_e = QE k_ph A t E_s        electrons, ``k_ph`` photons per lumen-second,

then ``n_e`` is Poisson distributed (shot noise), read noise ``N(0, sigma_r^2)`` is
added, the sum is clipped at the full-well capacity, amplified by the analog gain
``g`` and quantised: ``DN = clip(round(g n_e 255 / FW), 0, 255)``.

Parameters and their reasoning (none of them fitted to any figure of the paper):

- pixel pitch 3.0 um: the D405 colour imager (OmniVision OV9782, 1280 x 800 global
  shutter) has 3 um pixels; together with ``f_x = 674 px`` it gives ``f = 2.02 mm``.
- ``N = 2.0``, ``tau = 0.9``: typical of small fixed-focus modules (*assumed*).
- ``k_ph = 9.4e15`` photons/(lm s): a white phosphor LED has a luminous efficacy of
  radiation of about 300 lm/W at a mean photon energy of 3.55e-19 J (560 nm).
- ``QE = 0.35``: effective quantum efficiency of a green-filtered pixel, i.e. a
  luminance channel (*assumed*, typical for CMOS colour sensors).
- full well 10,000 e-, read noise 3 e- rms: typical of 3 um global-shutter pixels
  (*assumed*); at analog gain 1 one digital number is 39 e-.
- exposure 10 us ... 33 ms (the frame time at 30 fps), analog gain 1-16.
- Auto-exposure: an ideal region-of-interest metering (the RealSense SDK offers ROI
  auto-exposure), that puts the brightest 2 % of the marker region at 70 % of full scale;
  with too little light it runs to the maximum exposure and gain.
- Blur: Gaussian PSF of ``sigma^2 = sigma_0^2 + (c/4)^2`` [px] where ``sigma_0 = 0.5 px``
  (lens and demosaicing, *assumed*) and ``c`` is the thin-lens defocus circle
  ``c = A f |Z - Z_f| / (Z (Z_f - f))`` (aperture ``A = f/N``) with the focus at
  ``Z_f = 0.123 m``, the harmonic mean of the 7-50 cm "ideal range" of the D405, which
  is where a fixed-focus lens for that range is focused; ``c/4`` is the standard
  deviation of a uniform disk of diameter ``c``.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

__all__ = ["SensorParams", "Exposure", "auto_exposure", "defocus_sigma_px", "expose"]


@dataclass(frozen=True)
class SensorParams:
    """Sensor, lens and noise parameters (see the module docstring for the reasoning).

    ``noise=False`` turns shot and read noise off, ``blur=False`` the PSF off (for the
    convention tests); ``exposure_s``/``gain`` are used when ``auto_exposure`` is off.
    """

    pixel_pitch: float = 3.0e-6
    focal_length: float = 2.02e-3
    f_number: float = 2.0
    transmission: float = 0.9
    quantum_efficiency: float = 0.35
    photons_per_lumen_second: float = 9.4e15
    full_well_e: float = 10_000.0
    read_noise_e: float = 3.0
    bits: int = 8
    exposure_min_s: float = 10e-6
    exposure_max_s: float = 1.0 / 30.0
    gain_max: float = 16.0
    auto_exposure: bool = True
    ae_target: float = 0.7
    exposure_s: float = 5e-3
    gain: float = 1.0
    focus_distance: float = 0.123
    sigma0_px: float = 0.5
    noise: bool = True
    blur: bool = True

    @property
    def electrons_per_lux_second(self) -> float:
        """``QE k_ph A tau / (4 N^2)``: electrons per (lx of scene illuminance x s x rho)."""
        return (
            self.quantum_efficiency
            * self.photons_per_lumen_second
            * self.pixel_pitch**2
            * self.transmission
            / (4.0 * self.f_number**2)
        )

    @property
    def dn_per_electron(self) -> float:
        """Digital numbers per electron at analog gain 1."""
        return (2**self.bits - 1) / self.full_well_e


@dataclass(frozen=True)
class Exposure:
    """Exposure time [s] and analog gain [1] used for one image."""

    time_s: float
    gain: float


def auto_exposure(sensor: SensorParams, peak_rate_e_per_s: float) -> Exposure:
    """Exposure putting ``peak_rate_e_per_s`` (brightest metered pixels) at the AE target."""
    if not sensor.auto_exposure:
        return Exposure(sensor.exposure_s, sensor.gain)
    target_e = sensor.ae_target * sensor.full_well_e
    if peak_rate_e_per_s <= 0.0:
        return Exposure(sensor.exposure_max_s, sensor.gain_max)
    t = target_e / peak_rate_e_per_s
    if t <= sensor.exposure_max_s:
        return Exposure(max(t, sensor.exposure_min_s), 1.0)
    g = min(sensor.gain_max, target_e / (peak_rate_e_per_s * sensor.exposure_max_s))
    return Exposure(sensor.exposure_max_s, max(g, 1.0))


def defocus_sigma_px(sensor: SensorParams, Z: float) -> float:
    """PSF standard deviation [px] of a surface at depth ``Z`` [m] (module docstring)."""
    if not sensor.blur:
        return 0.0
    f = sensor.focal_length
    A = f / sensor.f_number
    Zf = sensor.focus_distance
    c = A * f * abs(Z - Zf) / (max(Z, 1e-6) * (Zf - f))
    c_px = c / sensor.pixel_pitch
    return float(np.sqrt(sensor.sigma0_px**2 + (c_px / 4.0) ** 2))


def blur(radiance: np.ndarray, sigma_px: float) -> np.ndarray:
    """Gaussian PSF (in place of the optics); kernel out to 3 sigma."""
    if sigma_px <= 0.0:
        return radiance
    k = 2 * int(np.ceil(3.0 * sigma_px)) + 1
    return cv2.GaussianBlur(radiance, (k, k), sigma_px, borderType=cv2.BORDER_CONSTANT)


def expose(
    rate_e_per_s: np.ndarray,
    sensor: SensorParams,
    exposure: Exposure,
    rng: np.random.Generator | None,
) -> np.ndarray:
    """Electron rate image [e-/s] -> uint8 image: shot noise, read noise, full well, gain.

    ``rng`` is required when ``sensor.noise`` is on (explicit generator, no global RNG).
    """
    mean_e = rate_e_per_s * exposure.time_s
    if sensor.noise:
        if rng is None:
            raise ValueError("sensor noise is on but no numpy Generator was given")
        e = rng.poisson(mean_e).astype(np.float32)
        e += np.float32(sensor.read_noise_e) * rng.standard_normal(e.shape, dtype=np.float32)
    else:
        e = mean_e.astype(np.float32, copy=False)
    np.clip(e, 0.0, sensor.full_well_e, out=e)
    dn = e * np.float32(exposure.gain * sensor.dn_per_electron)
    return np.clip(np.rint(dn), 0, 2**sensor.bits - 1).astype(np.uint8)


def background_noise_sigma_dn(sensor: SensorParams, exposure: Exposure) -> float:
    """Standard deviation [DN] of a pixel that receives no light (read noise only)."""
    if not sensor.noise:
        return 0.0
    return float(sensor.read_noise_e * exposure.gain * sensor.dn_per_electron)
