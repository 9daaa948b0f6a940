"""Cylinder walls (wheels) through the bindings: creation from keyword arguments, bad input,
a spinning wheel dragging a ball (shear along the surface velocity, torque against the spin),
and the contact listing against the wall force and contact count."""
import numpy as np
import pytest

import asphaltdem as adem


def _wheel_world(**cyl):
    w = adem.World(gravity=(0, 0, -9.81), lo=(0, 0, 0), hi=(1, 1, 1), threads=1)
    m = w.add_material(2650)
    w.set_contact_model(m, m, adem.LinearModel(kn=1e5, ks=1e5 * 2 / 7, friction=0.5,
                                               damping=0.2))
    wheel = adem.Cylinder(w, centre=(0.5, 0.5, 0.5), radius=0.1, material=m, **cyl)
    w.add_ball(m, (0.5, 0.5, 0.5 + 0.1 + 0.01 - 1e-6), 0.01)
    return w, wheel


def test_cylinder_defaults_and_bad_input():
    w = adem.World(lo=(0, 0, 0), hi=(1, 1, 1), threads=1)
    w.add_material(2650)
    c = adem.Cylinder(w)
    np.testing.assert_array_equal(c.position(), [0, 0, 0])
    assert c._def.radius == 0.1 and c._def.half_length == 0.025
    assert tuple(c._def.axis) == (0, 1, 0)
    for kw, needle in (({"radius": 0.0}, "def->radius = 0"),
                       ({"half_length": -1.0}, "def->half_length = -1"),
                       ({"axis": (0, 0, 0)}, "def->axis is the zero vector"),
                       ({"centre": (0, float("nan"), 0)}, "def->centre[1] = nan"),
                       ({"material": 5}, "material 5")):
        with pytest.raises(adem.Error, match="adem_fixture_cylinder_create"):
            adem.Cylinder(w, **kw)
        with pytest.raises(adem.Error, match=needle.replace("[", r"\[")):
            adem.Cylinder(w, **kw)
    with pytest.raises(adem.Error, match="w\\[0\\] = inf"):
        c.set_angular_velocity((float("inf"), 0, 0))
    with pytest.raises(adem.Error, match="wall 1"):
        c.wall_torque(1)
    c.translate((0.1, 0.2, 0.3))
    np.testing.assert_array_equal(c.position(), [0.1, 0.2, 0.3])
    assert c.contacts()["body"].shape == (0,)


def test_spinning_wheel_drags_ball():
    # the wheel spins at +1 rad/s about +y: its top moves along +x at 0.1 m/s and drags the
    # ball (Coulomb sliding, mu F_n); the torque about the axis is -lever x F_x < 0; the
    # reactions are minus the contact force (one contact: exactly), the torque the lever
    # cross product to 1e-12 of |lever| |F| (the lever is rounded once in the listing)
    w, wheel = _wheel_world()
    wheel.set_angular_velocity((0, 1.0, 0))
    wheel.set_velocity((0, 0, 0))
    it = adem.Integrator(w, dt=1e-5)
    it.run_steps(200)
    c = wheel.contacts()
    assert c["body"].tolist() == [0] and c["wall"].tolist() == [0]
    assert wheel.contact_count() == 1
    f, n, p = c["force"][0], c["normal"][0], c["point"][0]
    ft = f - np.dot(f, n) * n
    assert ft[0] > 0 and c["overlap"][0] > 0
    np.testing.assert_allclose(np.linalg.norm(n), 1.0, rtol=1e-15)
    np.testing.assert_array_equal(wheel.wall_force(), -f)
    lever = p - np.array([0.5, 0.5, 0.5])
    torque = wheel.wall_torque()
    np.testing.assert_allclose(torque, np.cross(lever, -f),
                               atol=1e-12 * np.linalg.norm(lever) * np.linalg.norm(f))
    assert torque[1] < 0
    assert w.get("velocity")[0][0] > 0
