"""The engine against a slow per-neuron reference, batched against looped, and determinism."""

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from reference import ReferenceStepper

from netspec import neurons
from netspec.engine import Engine
from netspec.pipeline import load

# every built-in type (plugins are tested by their authors), and linear's clipped variant
TYPES = sorted(neurons.builtin_names()) + ["linear_clipped"]


@st.composite
def networks(draw):
    n = draw(st.integers(1, 7))
    neurons, sources, targets = [], [], []
    for i in range(n):
        kind = draw(st.sampled_from(TYPES))
        nid = f"n{i}"
        entry = {"id": nid, "bias": draw(st.floats(-1, 1)), "init": draw(st.floats(-1, 1))}
        if kind == "linear_clipped":
            lo = draw(st.floats(-2, 0))
            entry.update(type="linear", clip=[lo, lo + draw(st.floats(0, 3))])
        else:
            entry["type"] = kind
        if kind == "threshold_sawtooth":
            entry["threshold"] = draw(st.floats(-0.5, 0.9))
            if draw(st.booleans()):
                entry["initial_rise_steps"] = draw(st.integers(1, 20))
                entry["initial_fall_steps"] = draw(st.integers(1, 20))
            entry["first_phase"] = draw(st.sampled_from(["skip", "remember"]))
        if kind == "leaky_tanh":
            entry["tau"] = draw(st.floats(0.1, 2.0))  # dt = 0.1 s at 10 Hz
            entry["init"] = draw(st.floats(-0.9, 0.9))
        neurons.append(entry)
        if kind == "vrn":
            sources.append((i, nid))
            targets += [(i, nid + ".x"), (i, nid + ".y")]
        else:
            sources.append((i, nid))
            targets.append((i, nid))
    synapses = []
    for _ in range(draw(st.integers(0, 3 * n))):
        i, pre = draw(st.sampled_from(sources))
        j, post = draw(st.sampled_from(targets))
        delay = 1
        if i < j and draw(st.booleans()):  # zero-delay only forward: never a cycle
            delay = 0
        synapses.append({"from": pre, "to": post, "weight": draw(st.floats(-1.5, 1.5)),
                         "delay": delay})
    inputs = {}
    if draw(st.booleans()) and targets:
        _, t = draw(st.sampled_from(targets))
        inputs[t] = draw(st.floats(-1, 1))
    return {"netspec": 1, "name": "gen", "rate_hz": 10, "neurons": neurons,
            "synapses": synapses,
            "behaviours": {"b": {"inputs": inputs}} if inputs else {}}


def compile_doc(tmp_path, doc):
    path = tmp_path / "gen.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return load(path)


@settings(max_examples=80, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(doc=networks())
def test_engine_matches_reference_loop(tmp_path, doc):
    """On generated networks (all neuron types, delays 0 and 1), engine == per-neuron loop."""
    loaded = compile_doc(tmp_path, doc)
    net = loaded.compiled
    inputs = dict(net.behaviours.get("b", {}))
    fast = Engine(net, inputs=inputs).run(40).to_numpy()
    slow = np.array(ReferenceStepper(loaded.resolved, inputs=inputs).run(40))
    np.testing.assert_allclose(fast, slow, rtol=1e-9, atol=1e-9)


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(doc=networks())
def test_batched_equals_looped_single_runs(tmp_path, doc):
    """B copies stepped together give each single run's trace."""
    loaded = compile_doc(tmp_path, doc)
    net = loaded.compiled
    inputs = dict(net.behaviours.get("b", {}))
    single = Engine(net, inputs=inputs).run(30).to_numpy()
    batched = Engine(net, batch=3, inputs=inputs).run(30).to_numpy()
    assert batched.shape == (31, 3, net.n)
    for b in range(3):
        np.testing.assert_allclose(batched[:, b, :], single, rtol=1e-12, atol=1e-12)


@pytest.fixture(scope="module")
def beetle(request):
    return load(request.config.rootpath / "networks" / "dung_beetle.yaml")


@pytest.mark.parametrize("behaviour", ["forward_walking", "backward_walking",
                                       "ball_rolling_flat", "ball_rolling_slope"])
def test_dung_beetle_matches_reference(beetle, behaviour):
    net = beetle.compiled
    inputs = net.behaviours[behaviour]
    fast = Engine(net, inputs=inputs).run(300).to_numpy()
    slow = np.array(ReferenceStepper(beetle.resolved, inputs=inputs).run(300))
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-10)


def test_same_inputs_same_trace_bit_for_bit(beetle):
    net = beetle.compiled
    a = Engine(net, inputs=net.behaviours["forward_walking"]).run(500).to_numpy()
    engine = Engine(net, inputs=net.behaviours["forward_walking"])
    engine.run(123)
    engine.reset()
    b = engine.run(500).to_numpy()
    assert a.tobytes() == b.tobytes()


def test_mi_sweep_per_copy_without_recompiling(beetle):
    """A batch with one MI per copy equals single runs compiled at each MI, and MI changes
    the CPG period as controller.md's table says."""
    net = beetle.compiled
    mis = np.array([0.01, 0.03, 0.05, 0.10])
    batched = Engine(net, batch=len(mis), params={"MI": mis}).run(700)
    periods = []
    for k, mi in enumerate(mis):
        single = Engine(net, params={"MI": mi}).run(700)
        np.testing.assert_allclose(batched.to_numpy()[:, k, :], single.to_numpy(), rtol=0,
                                   atol=1e-12)
        recompiled = load(beetle.path, {"MI": float(mi)}).compiled
        np.testing.assert_allclose(Engine(recompiled).run(700).to_numpy(), single.to_numpy(),
                                   rtol=0, atol=1e-12)
        c1 = single["CPG.C1"][300:]
        ups = np.where((c1[:-1] < 0) & (c1[1:] >= 0))[0]
        periods.append(np.mean(np.diff(ups)))
    assert periods == pytest.approx([144, 87.5, 66.7, 44.5], abs=1.5)


def test_row_zero_is_init_and_inputs_act_after_one_step(tmp_path):
    doc = {"netspec": 1, "name": "t", "rate_hz": 1,
           "neurons": [{"id": "I", "type": "linear", "init": 0.25},
                       {"id": "O", "type": "linear"}],
           "synapses": [{"from": "I", "to": "O", "weight": 2.0}],
           "behaviours": {"on": {"inputs": {"I": 1.0}}}}
    net = compile_doc(tmp_path, doc).compiled
    trace = Engine(net, inputs=net.behaviours["on"]).run(3)
    np.testing.assert_array_equal(trace.to_numpy(),
                                  [[0.25, 0.0], [1.0, 0.5], [1.0, 2.0], [1.0, 2.0]])


def test_zero_delay_chain_settles_within_one_step(root):
    """feedforward_chain: command(t) = clip(tanh(gain*osc_a(t) + drive)) at the same step."""
    loaded = load(root / "networks" / "feedforward_chain.yaml")
    net = loaded.compiled
    trace = Engine(net, inputs={"drive": 0.8}).run(60)
    osc, cmd = trace["osc_a"][1:], trace["command"][1:]
    np.testing.assert_allclose(cmd, np.clip(np.tanh(2.5 * osc + 0.8), -0.5, 0.5), atol=1e-12)


def test_compiled_arrays_are_frozen_and_reproducible(beetle, tmp_path):
    net = beetle.compiled
    again = load(beetle.path).compiled
    assert net.names == again.names and net.layout == again.layout
    np.testing.assert_array_equal(net.W, again.W)
    with pytest.raises(ValueError):
        net.W[0, 0] = 1.0
    net.to_npz(tmp_path / "beetle.npz")
    back = type(net).from_npz(tmp_path / "beetle.npz")
    assert back.names == net.names and back.dependent == net.dependent
    np.testing.assert_array_equal(back.W, net.W)
    assert net.W.shape == (119, 119) and net.n == 118


def test_float32_batched_stays_close_to_float64(beetle):
    net = beetle.compiled
    inputs = net.behaviours["forward_walking"]
    f64 = Engine(net, batch=2, inputs=inputs).run(300).to_numpy()
    f32 = Engine(net, batch=2, inputs=inputs, dtype=np.float32).run(300).to_numpy()
    assert f32.dtype == np.float64  # traces are float64 either way
    np.testing.assert_allclose(f32, f64, atol=2e-3)
    with pytest.raises(ValueError):
        Engine(net, dtype=np.float32)  # single-instance stepping is float64
