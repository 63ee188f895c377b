"""rate_maps: the Orthoglide's closed-form rates as data, the generic methods otherwise, and a
cross-check of the two on random Orthoglide points."""

from __future__ import annotations

import numpy as np
import pytest

from orthoglide_cas import kinematics as kin
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.kinematics.rates import Rates, rate_maps
from orthoglide_cas.mechanism import ClosedForms, Mechanism
from orthoglide_cas.mechanisms import LINEAR_DELTA, ORTHOGLIDE, RPR3, make_orthoglide
from orthoglide_cas.mechanisms.orthoglide import Orthoglide, as_orthoglide

NAMES = ("jacobian_a", "jacobian_b", "det_a", "det_b", "dx_drho", "joint_velocities",
         "joint_accelerations")


def _points(n=200, seed=1):
    """Random regular Orthoglide samples (X, rho, Xd, rhod, Xdd), coordinate first."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(-150.0, 150.0, (3, n))
    rho = kin.ikp(X)
    keep = (np.abs(kin.relative_det_a(X, rho)) > 1e-2) & np.all(np.abs(X - rho) > 5.0, axis=0)
    X, rho = X[:, keep], rho[:, keep]
    Xd = rng.normal(0.0, 100.0, X.shape)
    Xdd = rng.normal(0.0, 1000.0, X.shape)
    return X, rho, Xd, kin.joint_velocities(X, rho, Xd), Xdd


def _args(name, X, rho, Xd, rhod, Xdd):
    return {"joint_velocities": (X, rho, Xd),
            "joint_accelerations": (X, rho, Xd, rhod, Xdd)}.get(name, (X, rho))


ORTHOGLIDES = [ORTHOGLIDE, Orthoglide(), make_orthoglide("621/2"), Orthoglide(l=250),
               Orthoglide(joint_range=(100, 400)),
               Mechanism(name="copy", joints=ORTHOGLIDE.joints, pose=ORTHOGLIDE.pose,
                         constraints=ORTHOGLIDE.constraints, params={"l": 200},
                         home=dict(ORTHOGLIDE.home))]


@pytest.mark.parametrize("robot", ORTHOGLIDES, ids=lambda r: repr(r)[:30])
def test_orthoglide_gets_the_closed_forms(robot):
    maps = rate_maps(robot)
    assert isinstance(maps, Rates) and maps.route == "closed"
    for name in NAMES:
        assert getattr(maps, name) is getattr(kin, name)
        assert getattr(ORTHOGLIDE.closed_forms, name) is getattr(kin, name)
    pts = _points()
    for name in NAMES:
        got = getattr(maps, name)(*_args(name, *pts))
        want = getattr(kin, name)(*_args(name, *pts))
        assert np.array_equal(got, want)


@pytest.mark.parametrize("robot", [LINEAR_DELTA, RPR3], ids=lambda m: m.name)
def test_other_mechanisms_get_the_generic_methods(robot):
    maps = rate_maps(robot)
    assert maps.route == "generic"
    for name in NAMES:
        assert getattr(maps, name) == getattr(robot, name)


def test_generic_route_forced():
    maps = rate_maps(ORTHOGLIDE, route="generic")
    assert maps.route == "generic"
    for name in NAMES:
        assert getattr(maps, name) == getattr(ORTHOGLIDE, name)
    mech = rate_maps(Orthoglide(l=250), route="generic").dx_drho.__self__
    assert mech.params["l"] == 250


def test_orthoglide_equations_refused_by_as_orthoglide_stay_generic():
    # pose limits: the stages take the generic route for such a mechanism, so do its rates
    limited = Mechanism(name="limited", joints=ORTHOGLIDE.joints, pose=ORTHOGLIDE.pose,
                        constraints=ORTHOGLIDE.constraints, params={"l": 310},
                        home=dict(ORTHOGLIDE.home), limits={"x": (-100, 100)},
                        closed_forms=ORTHOGLIDE.closed_forms)
    assert as_orthoglide(limited) is None
    maps = rate_maps(limited)
    assert maps.route == "generic" and maps.dx_drho == limited.dx_drho


def test_a_table_of_another_mechanism_is_used():
    def fake(X, rho):
        return np.zeros(3)

    slide = Mechanism(name="slide", joints=LINEAR_DELTA.joints, pose=LINEAR_DELTA.pose,
                      constraints=LINEAR_DELTA.constraints, params=dict(LINEAR_DELTA.params),
                      home=dict(LINEAR_DELTA.home), closed_forms=ClosedForms(det_a=fake))
    maps = rate_maps(slide)
    assert maps.route == "closed" and maps.det_a is fake and maps.det_b == slide.det_b
    assert rate_maps(slide, route="generic").det_a == slide.det_a


def test_closed_forms_refuse_a_non_callable_rate():
    with pytest.raises(InputError, match="dx_drho must be callable"):
        ClosedForms(dx_drho=1)
    assert list(ORTHOGLIDE.closed_forms.rates) == list(NAMES)


def test_bad_arguments():
    with pytest.raises(InputError, match="route must be 'auto' or 'generic'"):
        rate_maps(ORTHOGLIDE, route="closed")
    with pytest.raises(InputError, match="robot must be an Orthoglide or a Mechanism"):
        rate_maps("delta")


def test_closed_forms_agree_with_the_generic_methods():
    """A real cross-check: the closed forms against the mechanism's derived expressions."""
    pts = _points(seed=7)
    assert pts[0].shape[1] > 100
    for robot in (ORTHOGLIDE, make_orthoglide(250)):
        closed, generic = rate_maps(robot), rate_maps(robot, route="generic")
        for name in NAMES:
            a = np.asarray(getattr(closed, name)(*_args(name, *pts)))
            b = np.asarray(getattr(generic, name)(*_args(name, *pts)))
            assert a.shape == b.shape, name
            scale = np.max(np.abs(b), axis=tuple(range(b.ndim - 1)), keepdims=True)
            assert np.all(np.abs(a - b) <= 1e-9 * scale), name


def test_ops_is_the_layers_one_route_choice():
    """ops: the Orthoglide's closed forms, else the solvers; the X-first entries follow it."""
    from orthoglide_cas.kinematics import solvers
    from orthoglide_cas.kinematics.rates import ops

    assert {ops(robot)[0].name for robot in ORTHOGLIDES} == {"closed"}
    assert ops(ORTHOGLIDE, "generic")[0].name == "generic"
    assert ops(LINEAR_DELTA)[0].name == ops(RPR3)[0].name == "table"
    limited = Mechanism(name="limited", joints=ORTHOGLIDE.joints, pose=ORTHOGLIDE.pose,
                        constraints=ORTHOGLIDE.constraints, params={"l": 310},
                        home=dict(ORTHOGLIDE.home), limits={"x": (-100, 100)})
    assert ops(limited)[0].name == "generic"
    o, og, mech = ops(Orthoglide(l=250))
    assert og.l == 250 and mech.params["l"] == 250
    X = np.array([[0.0, 10.0], [0.0, -5.0], [0.0, 20.0]])
    assert np.array_equal(kin.ikp(X, "+-+", Orthoglide(l=250)), o.ikp(og, X, "+-+"))
    assert np.array_equal(kin.ikp(X, robot=LINEAR_DELTA), solvers.ikp(LINEAR_DELTA, X))
    rho = kin.ikp(X, robot=LINEAR_DELTA)
    assert np.array_equal(kin.dkp(rho, robot=LINEAR_DELTA), solvers.dkp(LINEAR_DELTA, rho))
    with pytest.raises(InputError, match="robot must be an Orthoglide or a Mechanism"):
        ops("delta")
