"""The engine from Python: views, checks of dtype and shape, and the dynamics identities."""
import numpy as np
import pytest

import snakesim

# ABA, RNEA and CRBA agree to round-off on a 16-link chain (the C++ tests hold them to 1e-9)
DYNAMICS_TOL = 1e-9
# run() shortens a step to land on output times, so stepping by hand at dt
# differs from it by round-off in the step lengths only
STEP_ROUNDOFF_TOL = 1e-12


@pytest.fixture(scope="module")
def system(demo_path):
    return snakesim.System(snakesim.load(demo_path))


def test_model_and_data_shapes(system):
    model = system.model
    data = system.initial_data()
    nv = model.nv
    assert model.nlink == 16 and model.njoint == 15 and nv == 3 + 15
    for name in ("q", "v", "qacc", "qfrc_actuator", "qfrc_passive"):
        arr = getattr(data, name)
        assert arr.dtype == np.float64 and arr.shape == (nv,), name
    assert data.act.shape == (model.na,) and data.act_dot.shape == (model.na,)
    # the dense mass matrix is sized by crba() on first use (memory linear in N)
    assert data.M.shape == (0, 0)
    snakesim.forward_kinematics(model, data)
    snakesim.crba(model, data)
    assert data.M.shape == (nv, nv) and data.M.dtype == np.float64
    assert model.mass.shape == (model.nbody,) and model.link_length.shape == (16,)
    assert model.total_mass == pytest.approx(1.6)


def test_state_arrays_are_views(system):
    data = system.initial_data()
    q = data.q
    q[4] = 0.25                                  # writes the Data's memory
    assert data.q[4] == 0.25
    assert np.shares_memory(data.q, q)
    data.q = np.full(system.model.nv, 0.1)       # assignment copies into the same memory
    assert q[4] == 0.1


def test_wrong_dtype_or_shape_names_argument_and_shape(system):
    model = system.model
    data = system.initial_data()
    nv = model.nv
    snakesim.forward_kinematics(model, data)
    with pytest.raises(TypeError, match=rf"qacc: expected dtype float64 and shape \({nv},\)"):
        snakesim.rnea(model, data, np.zeros(nv, dtype=np.int64))
    with pytest.raises(TypeError, match="qacc"):
        snakesim.rnea(model, data, np.zeros(nv, dtype=np.float32))
    with pytest.raises(ValueError, match=rf"qacc: expected shape \({nv},\), got \(3,\)"):
        snakesim.rnea(model, data, np.zeros(3))
    with pytest.raises(ValueError, match=rf"q: expected shape \({nv},\), got \({nv}, 1\)"):
        data.q = np.zeros((nv, 1))
    with pytest.raises(TypeError, match="v: expected dtype float64"):
        data.v = np.zeros(nv, dtype=np.int32)
    # a Data of another model
    other = snakesim.System(snakesim.scenario_from_dict({"robot": {"links": 4}}))
    with pytest.raises(ValueError, match="data"):
        snakesim.aba(model, other.initial_data())


def test_aba_rnea_crba_agree(system):
    model = system.model
    data = snakesim.Data(model)
    rng = np.random.default_rng(7)
    data.q = rng.uniform(-1, 1, model.nv)
    data.v = rng.uniform(-1, 1, model.nv)
    data.qfrc_actuator = rng.uniform(-0.1, 0.1, model.nv)
    snakesim.forward_kinematics(model, data)
    view = data.qacc
    assert snakesim.aba(model, data) is None
    assert np.shares_memory(view, data.qacc)      # aba wrote into the memory the view shows
    qacc = view.copy()
    # rnea(aba(tau)) == tau
    tau = snakesim.rnea(model, data, qacc)
    assert np.max(np.abs(tau - data.qfrc_actuator)) < DYNAMICS_TOL
    # M qacc + b == tau with b = rnea(0)
    M = snakesim.crba(model, data).copy()
    b = snakesim.rnea(model, data, np.zeros(model.nv))
    assert np.max(np.abs(M @ qacc + b - data.qfrc_actuator)) < DYNAMICS_TOL
    assert np.allclose(M, M.T, rtol=0, atol=DYNAMICS_TOL)


def test_forward_and_step_match_run(demo_path):
    # stepping the system by hand gives the run's trajectory (same integrator, same steps)
    sc = snakesim.load(demo_path, set={"run.duration": 0.05})
    res = snakesim.run(sc)
    system = snakesim.System(sc)
    data = system.initial_data()
    system.forward(data)
    assert data.qacc.shape == (system.model.nv,)
    for _ in range(250):
        snakesim.step(system, data, sc.dt)
    taken = snakesim.step(system, data, sc.dt, steps=250)
    assert taken == pytest.approx(250 * sc.dt)
    assert data.time == pytest.approx(0.05)
    assert data.q[0] == pytest.approx(res.trajectory["base_x_m"][-1], rel=0, abs=STEP_ROUNDOFF_TOL)
    assert data.q[2] == pytest.approx(res.trajectory["base_heading_rad"][-1], rel=0, abs=STEP_ROUNDOFF_TOL)
    assert data.q[3] == pytest.approx(res.trajectory["phi_1_rad"][-1], rel=0, abs=STEP_ROUNDOFF_TOL)


def test_step_rejects_bad_dt(system):
    data = system.initial_data()
    with pytest.raises(ValueError, match="dt"):
        snakesim.step(system, data, 0.0)
