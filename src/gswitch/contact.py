"""Contact laws of the electrode: force ``P(delta, delta')`` once the moving contact meets it.

``delta = u - d`` is the penetration [m] and ``delta'`` its rate [m/s]; ``v_minus`` is the
approach speed at the start of the current contact [m/s]. Every law is clamped at zero: an
electrode pushes, it never pulls.

Sources
-------
- MSC Software, *Adams Solver help: IMPACT function* and *Adams View help: Contact Parameters*
  (default stiffness 1e5 N/mm, exponent 2.2, damping 10 N s/mm, penetration depth 0.1 mm).
- K. H. Hunt, F. R. E. Crossley, "Coefficient of restitution interpreted as damping in
  vibroimpact", J. Appl. Mech. 42 (1975) 440, doi:10.1115/1.3423596.
- H. M. Lankarani, P. E. Nikravesh, "A contact force model with hysteresis damping for impact
  analysis of multibody systems", J. Mech. Des. 112 (1990) 369, doi:10.1115/1.2912617.
- P. Flores, M. Machado, M. T. Silva, J. M. Martins, "On the continuous contact force models for
  soft materials in multibody dynamics", Multibody Syst. Dyn. 25 (2011) 357,
  doi:10.1007/s11044-010-9237-4.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .errors import InputError, check_array

__all__ = [
    "ContactLaw",
    "Impact",
    "HuntCrossley",
    "LankaraniNikravesh",
    "Flores",
    "KelvinVoigt",
    "step",
    "LAWS",
    "get_law",
]

ADAMS_DEFAULT_STIFFNESS = 1.0e5 * 1000.0**2.2  # 1e5 N/mm^2.2 in N/m^2.2 [Adams View help]
ADAMS_DEFAULT_DAMPING = 1.0e4  # 10 N s/mm = 1e4 N s/m [Adams View help]
ADAMS_DEFAULT_PENETRATION = 1.0e-4  # 0.1 mm [Adams View help]


def step(x, x0: float, h0, x1, h1):
    """Adams STEP function: cubic blend from ``h0`` at ``x0`` to ``h1`` at ``x1``.

    .. math:: \\mathrm{STEP} = h_0 + (h_1 - h_0) D^2 (3 - 2D), \\quad
              D = \\mathrm{clip}((x - x_0)/(x_1 - x_0), 0, 1)

    Parameters
    ----------
    x : array_like
        Argument.
    x0, x1 : float or array_like
        Start and end of the blend, ``x1 > x0``.
    h0, h1 : float or array_like
        Values before ``x0`` and after ``x1``.

    Returns
    -------
    ndarray
        The blended value.

    Examples
    --------
    >>> float(step(0.5, 0.0, 0.0, 1.0, 1.0))
    0.5
    """
    d = np.clip((np.asarray(x, dtype=float) - x0) / (np.asarray(x1) - x0), 0.0, 1.0)
    return h0 + (np.asarray(h1) - h0) * d * d * (3.0 - 2.0 * d)


class ContactLaw:
    """Base of the contact laws. Subclasses are frozen dataclasses of SI floats or arrays."""

    #: True when the law is linear in (delta, delta') so the engine can solve it in closed form.
    linear: bool = False
    #: Name used by the CLI and study files.
    name: str = ""

    def force(self, delta, delta_dot, v_minus=None):
        """Contact force [N] for penetration ``delta`` [m], its rate [m/s] and approach speed.

        Parameters
        ----------
        delta : ndarray
            Penetration ``u - d`` [m]; the force is zero where it is <= 0.
        delta_dot : ndarray
            Penetration rate [m/s].
        v_minus : ndarray
            Approach speed at the start of the contact [m/s] (used by restitution laws).

        Returns
        -------
        ndarray
            Force [N], >= 0.
        """
        vm = np.zeros_like(np.asarray(delta, dtype=float)) if v_minus is None else v_minus
        return self.kernel(self.arrays(), np.asarray(delta, dtype=float),
                           np.asarray(delta_dot, dtype=float), vm)

    @staticmethod
    def kernel(p: dict, delta, delta_dot, v_minus):
        """Force [N] from a dict of the law's fields ``p`` (arrays broadcasting with delta)."""
        raise NotImplementedError

    def arrays(self) -> dict[str, np.ndarray | float]:
        """Numeric fields as a dict (name -> value)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}  # type: ignore[arg-type]

    def replace(self, **changes) -> ContactLaw:
        """A copy with some fields changed."""
        vals = self.arrays()
        unknown = set(changes) - set(vals)
        if unknown:
            raise InputError(
                f"{type(self).__name__} has no field {sorted(unknown)[0]!r}; "
                f"fields are {sorted(vals)}"
            )
        vals.update(changes)
        return type(self)(**vals)


def _hertz_like(p, delta, delta_dot, v_minus, factor):
    pen = np.maximum(delta, 0.0)
    vm = np.where(np.asarray(v_minus) > 0, v_minus, np.inf)
    f = p["stiffness"] * pen ** p["exponent"] * (1.0 + factor * delta_dot / vm)
    return np.where(delta > 0, np.maximum(f, 0.0), 0.0)


@dataclass(frozen=True)
class Impact(ContactLaw):
    """ADAMS IMPACT contact law (the paper's "Impact" algorithm).

    .. math:: P = \\max\\left(0,\\; K \\delta^e + \\mathrm{STEP}(\\delta, 0, 0, d_{max},
              C_{max})\\, \\dot\\delta\\right), \\quad \\delta > 0

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m^e]. Default: the Adams default 1e5 N/mm^2.2 = 3.98e11 N/m^2.2.
    exponent : float
        Force exponent ``e`` [-], default 2.2.
    damping : float
        Maximum damping ``C_max`` [N s/m], default 1e4 (10 N s/mm).
    penetration : float
        Penetration ``d_max`` [m] at which full damping applies, default 1e-4 (0.1 mm).

    Notes
    -----
    Adams writes it in the distance ``x`` between the bodies, ``k (x1 - x)^e -
    STEP(x, x1 - dmax, Cmax, x1, 0) x'``; with ``delta = x1 - x`` this is the form above.
    Source: MSC Adams Solver help, IMPACT; defaults from Adams View help, Contact Parameters.
    """

    stiffness: float = ADAMS_DEFAULT_STIFFNESS
    exponent: float = 2.2
    damping: float = ADAMS_DEFAULT_DAMPING
    penetration: float = ADAMS_DEFAULT_PENETRATION
    name = "impact"

    def __post_init__(self) -> None:
        _validate(self, positive=("stiffness", "exponent", "penetration"),
                  nonnegative=("damping",), units=dict(stiffness="N/m^e", exponent="-",
                  damping="N s/m", penetration="m"))

    @staticmethod
    def kernel(p, delta, delta_dot, v_minus=None):
        pen = np.maximum(delta, 0.0)
        cdamp = step(pen, 0.0, 0.0, p["penetration"], p["damping"])
        f = p["stiffness"] * pen ** p["exponent"] + cdamp * delta_dot
        return np.where(delta > 0, np.maximum(f, 0.0), 0.0)


@dataclass(frozen=True)
class HuntCrossley(ContactLaw):
    """Hunt-Crossley contact law.

    .. math:: P = K \\delta^n \\left(1 + \\tfrac{3}{2}(1 - e)\\,\\dot\\delta / v^-\\right)

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m^n].
    restitution : float
        Coefficient of restitution ``e`` in (0, 1] [-].
    exponent : float
        ``n`` [-], 3/2 for Hertz.

    Source: Hunt & Crossley (1975), doi:10.1115/1.3423596.
    """

    stiffness: float
    restitution: float = 0.8
    exponent: float = 1.5
    name = "hunt-crossley"

    def __post_init__(self) -> None:
        _validate_restitution(self)

    @staticmethod
    def kernel(p, delta, delta_dot, v_minus):
        return _hertz_like(p, delta, delta_dot, v_minus, 1.5 * (1.0 - p["restitution"]))


@dataclass(frozen=True)
class LankaraniNikravesh(ContactLaw):
    """Lankarani-Nikravesh contact law.

    .. math:: P = K \\delta^n \\left(1 + \\tfrac{3 (1 - e^2)}{4}\\,\\dot\\delta / v^-\\right)

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m^n].
    restitution : float
        Coefficient of restitution ``e`` in (0, 1] [-].
    exponent : float
        ``n`` [-], 3/2 for Hertz.

    Source: Lankarani & Nikravesh (1990), doi:10.1115/1.2912617.
    """

    stiffness: float
    restitution: float = 0.8
    exponent: float = 1.5
    name = "lankarani-nikravesh"

    def __post_init__(self) -> None:
        _validate_restitution(self)

    @staticmethod
    def kernel(p, delta, delta_dot, v_minus):
        e = p["restitution"]
        return _hertz_like(p, delta, delta_dot, v_minus, 0.75 * (1.0 - e * e))


@dataclass(frozen=True)
class Flores(ContactLaw):
    """Flores et al. (2011) contact law.

    .. math:: P = K \\delta^n \\left(1 + \\tfrac{8 (1 - e)}{5 e}\\,\\dot\\delta / v^-\\right)

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m^n].
    restitution : float
        Coefficient of restitution ``e`` in (0, 1] [-].
    exponent : float
        ``n`` [-], 3/2 for Hertz.

    Source: Flores et al. (2011), doi:10.1007/s11044-010-9237-4.
    """

    stiffness: float
    restitution: float = 0.8
    exponent: float = 1.5
    name = "flores"

    def __post_init__(self) -> None:
        _validate_restitution(self)

    @staticmethod
    def kernel(p, delta, delta_dot, v_minus):
        e = p["restitution"]
        return _hertz_like(p, delta, delta_dot, v_minus, 1.6 * (1.0 - e) / e)


@dataclass(frozen=True)
class KelvinVoigt(ContactLaw):
    """Linear spring-dashpot (Kelvin-Voigt) contact, solved in closed form by the engine.

    .. math:: P = \\max(0,\\; K \\delta + C \\dot\\delta), \\quad \\delta > 0

    Parameters
    ----------
    stiffness : float
        ``K`` [N/m].
    damping : float
        ``C`` [N s/m], default 0 (elastic).
    """

    stiffness: float
    damping: float = 0.0
    linear = True
    name = "kelvin-voigt"

    def __post_init__(self) -> None:
        _validate(self, positive=("stiffness",), nonnegative=("damping",),
                  units=dict(stiffness="N/m", damping="N s/m"))

    @staticmethod
    def kernel(p, delta, delta_dot, v_minus=None):
        f = p["stiffness"] * delta + p["damping"] * delta_dot
        return np.where(delta > 0, np.maximum(f, 0.0), 0.0)


def _validate(obj, positive=(), nonnegative=(), units=None):
    units = units or {}
    cls = type(obj).__name__
    for name in positive:
        object.__setattr__(obj, name, check_array(f"{cls}.{name}", getattr(obj, name),
                                                  unit=units.get(name, "-"), positive=True))
    for name in nonnegative:
        object.__setattr__(obj, name, check_array(f"{cls}.{name}", getattr(obj, name),
                                                  unit=units.get(name, "-"), nonnegative=True))


def _validate_restitution(obj):
    _validate(obj, positive=("stiffness", "exponent", "restitution"),
              units=dict(stiffness="N/m^n", exponent="-", restitution="-"))
    e = np.asarray(obj.restitution)
    if (e > 1).any():
        raise InputError(
            f"{type(obj).__name__}.restitution must be in (0, 1]; got {float(e.max())}"
        )


LAWS: dict[str, type[ContactLaw]] = {
    "impact": Impact,
    "hunt-crossley": HuntCrossley,
    "lankarani-nikravesh": LankaraniNikravesh,
    "flores": Flores,
    "kelvin-voigt": KelvinVoigt,
}


def get_law(name: str) -> type[ContactLaw]:
    """Contact-law class by its name (``impact``, ``hunt-crossley``, ``lankarani-nikravesh``,
    ``flores``, ``kelvin-voigt``; underscores and case are ignored)."""
    key = str(name).strip().lower().replace("_", "-")
    if key not in LAWS:
        raise InputError(f"contact law {name!r} is unknown; choose one of {sorted(LAWS)}")
    return LAWS[key]
