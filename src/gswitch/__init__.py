"""gswitch: shock response, closure and design of inertial switches."""

from .contact import Flores, HuntCrossley, Impact, KelvinVoigt, LankaraniNikravesh
from .errors import InputError
from .switch import Switch

G = 9.80665  # standard gravity [m/s^2] (CGPM 1901)

__all__ = [
    "G",
    "Switch",
    "InputError",
    "Impact",
    "HuntCrossley",
    "LankaraniNikravesh",
    "Flores",
    "KelvinVoigt",
]
__version__ = "0.1.0"
