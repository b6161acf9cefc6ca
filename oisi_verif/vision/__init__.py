"""Vision layer: the D405 camera pair, the LED, ArUco rendering and detection, PnP,
the two-camera fusion of eq (5) and the co-simulation units built on them.

Frames (all right-handed, SI units):

- ``W``: world;
- ``E``: end effector = centre of the active interface's docking face, ``z_E`` along
  the approach direction (out of the face), ``x_E`` along the camera baseline;
- ``C1``, ``C2``: OpenCV camera frames (``x`` right, ``y`` down, ``z`` forward);
- ``G``: module (payload) frame, origin at the centre of the module face, ``z_G``
  the outward normal of that face;
- ``M``: one ArUco marker (OpenCV convention: origin at the marker centre, ``x``
  right, ``y`` up in the marker image, ``z`` out of the printed face).

``T_B^A`` (``T_B_A`` in code) is the 4x4 homogeneous transform taking coordinates in
``B`` to coordinates in ``A``; eq (5) reads ``T_G^W = T_E^W T_C^E T_G^C``.
"""
