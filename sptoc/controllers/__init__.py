"""The paper's heading controllers, one module per family (see :mod:`sptoc.controllers.base`).

- ``toc``: TOC (17) with the relaxed stop (39), on the true state;
- ``rtoc``: RTOC (30), (31), (33) on MC-RESO (22) estimates;
- ``mc-adrc``: MC-ADRC (23)-(25) with self-tuning (29);
- ``sptoc``: the soft-switching PTOC (34)-(37);
- ``sytoc``: beyond the paper, near-time-optimal control on the sway-yaw model (3).

They are registered by name in :mod:`sptoc.registry` (``make_controller``).
"""

from __future__ import annotations

from sptoc.controllers.base import Controller, Design
from sptoc.controllers.mcadrc import MCADRC
from sptoc.controllers.rtoc import RTOC
from sptoc.controllers.sptoc import SPTOC
from sptoc.controllers.sytoc import SYTOC
from sptoc.controllers.toc import TOC

__all__ = ["Controller", "Design", "MCADRC", "RTOC", "SPTOC", "SYTOC", "TOC"]
