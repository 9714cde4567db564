"""gswitch: shock response, closure and design of inertial switches.

A small curated API; everything is SI inside (kg, m, s, N, m/s^2). See the README.
"""

from .contact import Flores, HuntCrossley, Impact, KelvinVoigt, LankaraniNikravesh
from .errors import InputError
from .pulses import (
    G,
    HalfSine,
    Haversine,
    InitialPeakSawtooth,
    Rectangular,
    Tabulated,
    TerminalPeakSawtooth,
    Trapezoid,
    Triangle,
)
from .simulate import Response, simulate
from .switch import Switch
from .theory import peak, response, shock_spectrum

__all__ = [
    "G",
    "Switch",
    "InputError",
    "Impact",
    "HuntCrossley",
    "LankaraniNikravesh",
    "Flores",
    "KelvinVoigt",
    "HalfSine",
    "Haversine",
    "Rectangular",
    "Trapezoid",
    "Triangle",
    "InitialPeakSawtooth",
    "TerminalPeakSawtooth",
    "Tabulated",
    "simulate",
    "Response",
    "response",
    "peak",
    "shock_spectrum",
]
__version__ = "0.1.0"
