"""Contact models (contact.h)."""

import ctypes

from . import _structs as S
from ._lib import Handle, call, lib

LAWS = {0: "linear", 1: "burgers"}
STIFFNESS_MODES = {"contact": 0, "modulus": 1}
DAMPING_MODES = {"ratio": 0, "restitution": 1}


def _mode(table, value, what):
    if isinstance(value, int) and value in table.values():
        return value
    try:
        return table[value]
    except (KeyError, TypeError):
        raise ValueError("%s must be one of %s, got %r" % (what, ", ".join(map(repr, table)),
                                                          value)) from None


class ContactModel(Handle):
    """An immutable contact-model handle (adem_contact_model).

    World.set_contact_model() copies the model into the world, so the handle may be closed
    (or collected) afterwards.
    """

    _destroy = "adem_contact_model_destroy"

    @property
    def law(self):
        """'linear' or 'burgers'."""
        code = lib.adem_contact_model_law(self._require())
        return LAWS.get(code, code)


class LinearModel(ContactModel):
    """Linear spring-dashpot law with Coulomb friction (adem_linear_def).

    Arguments left at None keep the C defaults of adem_linear_def_init():
    kn = 1e5 N/m, ks = 1e5 * 2/7 N/m (CONTACT mode; setting kn does not change ks),
    emod = 55.5e9 Pa and kratio = 2.5 (MODULUS mode), friction = 0.5,
    damping = 0 (a ratio, or the restitution e in (0, 1] with damping_mode='restitution'),
    damping_mode = 'ratio', stiffness_mode = 'contact', clip_attraction = False.
    """

    def __init__(self, *, kn=None, ks=None, friction=None, damping=None, damping_mode=None,
                 stiffness_mode=None, emod=None, kratio=None, clip_attraction=None):
        d = S.LinearDef()
        lib.adem_linear_def_init(ctypes.byref(d))
        for name, v in (("kn", kn), ("ks", ks), ("friction", friction), ("damping", damping),
                        ("emod", emod), ("kratio", kratio)):
            if v is not None:
                setattr(d, name, float(v))
        if damping_mode is not None:
            d.damping_mode = _mode(DAMPING_MODES, damping_mode, "damping_mode")
        if stiffness_mode is not None:
            d.stiffness_mode = _mode(STIFFNESS_MODES, stiffness_mode, "stiffness_mode")
        if clip_attraction is not None:
            d.clip_attraction = 1 if clip_attraction else 0
        out = ctypes.c_void_p()
        call(lib.adem_contact_model_linear_create, ctypes.byref(out), ctypes.byref(d))
        self._ptr = out.value
        self._def = d

    @property
    def definition(self):
        """The adem_linear_def used, as a dict (modes by name, version left out)."""
        d = self._def.as_dict()
        d.pop("version")
        inv = {v: k for k, v in STIFFNESS_MODES.items()}
        d["stiffness_mode"] = inv.get(d["stiffness_mode"], d["stiffness_mode"])
        inv = {v: k for k, v in DAMPING_MODES.items()}
        d["damping_mode"] = inv.get(d["damping_mode"], d["damping_mode"])
        d["clip_attraction"] = bool(d["clip_attraction"])
        return d

    def __repr__(self):
        return "LinearModel(%s)" % ", ".join("%s=%r" % kv for kv in self.definition.items())


TENSION_MODES = {"bonded": 0, "all": 1, "none": 2}
KELVIN_UPDATES = {"trapezoidal": 0, "exponential": 1}
_MICRO_FIELDS = ("K_mn", "C_mn", "K_kn", "C_kn", "K_ms", "C_ms", "K_ks", "C_ks")


class BurgersModel(ContactModel):
    """Burger's viscoelastic contact law (adem_burgers_def): Kelvin (K_k || C_k) in series
    with Maxwell (K_m, C_m), normal (n) and shear (s), plus a Coulomb slider.

    Arguments left at None keep the C defaults of adem_burgers_def_init(): K_mn = 1e5 N/m,
    C_mn = 1e7 N s/m, K_kn = 2.4e4 N/m, C_kn = 3.6e5 N s/m, each shear value = the default
    normal one / 2.7 (setting a normal value does not change the shear one), friction = 0.5,
    tension_mode = 'bonded' ('all', 'none'), tensile_strength = shear_strength = 0
    (unbreakable), kelvin_update = 'trapezoidal' ('exponential'). math.inf is allowed where
    the header allows INFINITY (C_m: no Maxwell dashpot; K_k: no Kelvin element).
    """

    def __init__(self, *, K_mn=None, C_mn=None, K_kn=None, C_kn=None, K_ms=None, C_ms=None,
                 K_ks=None, C_ks=None, friction=None, tension_mode=None,
                 tensile_strength=None, shear_strength=None, kelvin_update=None):
        d = S.BurgersDef()
        lib.adem_burgers_def_init(ctypes.byref(d))
        vals = dict(K_mn=K_mn, C_mn=C_mn, K_kn=K_kn, C_kn=C_kn, K_ms=K_ms, C_ms=C_ms,
                    K_ks=K_ks, C_ks=C_ks, friction=friction, tensile_strength=tensile_strength,
                    shear_strength=shear_strength)
        for name, v in vals.items():
            if v is not None:
                setattr(d, name, float(v))
        if tension_mode is not None:
            d.tension_mode = _mode(TENSION_MODES, tension_mode, "tension_mode")
        if kelvin_update is not None:
            d.kelvin_update = _mode(KELVIN_UPDATES, kelvin_update, "kelvin_update")
        out = ctypes.c_void_p()
        call(lib.adem_contact_model_burgers_create, ctypes.byref(out), ctypes.byref(d))
        self._ptr = out.value
        self._def = d

    @classmethod
    def from_micro(cls, micro, **kw):
        """From the eight spring and dashpot values of an asphaltdem.material.BurgersMicro
        (e.g. material.micro_from_macro()); other settings as keywords."""
        return cls(**{name: getattr(micro, name) for name in _MICRO_FIELDS}, **kw)

    @property
    def definition(self):
        d = self._def.as_dict()
        d.pop("version")
        inv = {v: k for k, v in TENSION_MODES.items()}
        d["tension_mode"] = inv.get(d["tension_mode"], d["tension_mode"])
        inv = {v: k for k, v in KELVIN_UPDATES.items()}
        d["kelvin_update"] = inv.get(d["kelvin_update"], d["kelvin_update"])
        return d

    def __repr__(self):
        return "BurgersModel(%s)" % ", ".join("%s=%r" % kv for kv in self.definition.items())
