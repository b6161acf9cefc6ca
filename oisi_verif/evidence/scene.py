"""Re-export of :mod:`oisi_verif.cosim.scene` (the scene helpers live with the engine so
that model units can describe their geometry without depending on the evidence layer)."""

from ..cosim.scene import *  # noqa: F401,F403
from ..cosim.scene import (LINE_LIST, LINE_LOOP, LINE_STRIP, arrow, complete, cube,  # noqa: F401
                           cylinder, entity, line, line_loop, mesh, pose, rgba, sphere, text,
                           triangles)
