"""clothlab: bimanual cloth and textile manipulation experiments in simulation.

Importing this package is cheap: it pulls in no simulation or learning engine (warp, newton,
torch, mujoco, pinocchio). Those are imported by the modules that need them.
"""

from clothlab.errors import ClothlabError

__version__ = "0.1.0"

__all__ = ["ClothlabError", "__version__"]
