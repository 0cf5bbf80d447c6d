"""Large networks: W stored sparse gives the same traces as dense (every engine path), and a
population/projection network of 100 000 neurons loads, compiles and steps."""

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from test_engine import networks

from netspec.engine import Engine, compile
from netspec.engine.sparse import CSR
from netspec.pipeline import load, loads


@pytest.fixture
def force_sparse(monkeypatch):
    def compiled(network):
        monkeypatch.setattr(compile, "DENSE_NEURONS", 0)
        monkeypatch.setattr(compile, "DENSE_MAX_BYTES", 0)
        try:
            return compile.compile_network(network.resolved)
        finally:
            monkeypatch.undo()
    return compiled


@settings(max_examples=50, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(doc=networks())
def test_sparse_equals_dense_on_generated_networks(force_sparse, doc):
    net = loads(yaml.safe_dump(doc, sort_keys=False))
    dense, sparse = net.compile(), force_sparse(net)
    assert isinstance(sparse.W, CSR) and not isinstance(dense.W, CSR)
    inputs = dict(dense.behaviours.get("b", {}))
    a = Engine(dense, inputs=inputs).run(30).to_numpy()
    b = Engine(sparse, inputs=inputs).run(30).to_numpy()
    np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12)
    ab = Engine(dense, batch=2, inputs=inputs).run(20).to_numpy()
    bb = Engine(sparse, batch=2, inputs=inputs).run(20).to_numpy()
    np.testing.assert_allclose(bb, ab, rtol=1e-12, atol=1e-12)


def test_sparse_beetle_with_per_copy_parameters(force_sparse, root):
    net = load(root / "networks" / "dung_beetle.yaml")
    dense, sparse = net.compile(), force_sparse(net)
    mis = [0.01, 0.03, 0.1]
    a = Engine(dense, batch=3, params={"MI": mis}).run(300, behaviour="forward_walking")
    b = Engine(sparse, batch=3, params={"MI": mis}).run(300, behaviour="forward_walking")
    np.testing.assert_allclose(b.to_numpy(), a.to_numpy(), atol=1e-12)
    single = Engine(sparse, params={"MI": 0.05}).run(300, behaviour="ball_rolling_flat")
    ref = Engine(dense, params={"MI": 0.05}).run(300, behaviour="ball_rolling_flat")
    np.testing.assert_allclose(single.to_numpy(), ref.to_numpy(), atol=1e-12)


def test_csr_matches_dense_products():
    rng = np.random.default_rng(0)
    dense = np.where(rng.random((40, 30)) < 0.1, rng.normal(size=(40, 30)), 0.0)
    dense[5] = 0.0  # an empty row
    r, c = np.nonzero(dense)
    m = CSR.from_coo(np.r_[r, r[:3]], np.r_[c, c[:3]], np.r_[dense[r, c], [1.0, 2.0, 3.0]],
                     dense.shape)
    dense[r[:3], c[:3]] += [1.0, 2.0, 3.0]  # duplicates add up
    x, X = rng.normal(size=30), rng.normal(size=(30, 4))
    np.testing.assert_allclose(m @ x, dense @ x, atol=1e-12)
    np.testing.assert_allclose(m @ X, dense @ X, atol=1e-12)
    np.testing.assert_allclose(m.toarray(), dense)
    assert m[r[0], c[0]] == dense[r[0], c[0]] and m[5, 0] == 0.0
    np.testing.assert_allclose(m.take_rows([3, 1]).toarray(), dense[[3, 1]])


BIG = """netspec: 1
name: big
rate_hz: 100
neurons:
  - {{id: a, type: tanh, count: {n}, init: 0.1}}
  - {{id: b, type: linear, count: {n}}}
projections:
  - {{from: a, to: b, rule: one_to_one, weight: 0.5}}
  - {{from: b, to: a, rule: fixed_probability, p: {p}, seed: 1, weight: 0.3}}
"""


def test_a_hundred_thousand_neurons_check_compile_and_step():
    """Well inside the file-size limit, and far from what a dense W would need (80 GB)."""
    net = loads(BIG.format(n=50_000, p=7 / 50_000))
    c = net.compile()
    assert c.n == 100_000 and isinstance(c.W, CSR) and c.W.nnz < 500_000
    t = Engine(c).run(3)
    assert t["b[7]"][1] == pytest.approx(0.5 * 0.1)
    assert np.isfinite(t.to_numpy()).all()


HEAD = "netspec: 1\nname: p\nrate_hz: 10\nneurons:\n  - {id: a, type: tanh, count: 3}\n" \
       "  - {id: b, type: linear, count: 3}\n  - {id: c, type: linear, count: 2}\n"


def synapses(text):
    return sorted((s.pre, s.post, s.weight.value) for s in loads(HEAD + text).resolved.synapses)


def test_projection_rules():
    assert synapses("projections:\n  - {from: a, to: b, rule: one_to_one, weight: 2}\n") == [
        ("a[0]", "b[0]", 2.0), ("a[1]", "b[1]", 2.0), ("a[2]", "b[2]", 2.0)]
    assert len(synapses("projections:\n  - {from: a, to: c, rule: all_to_all}\n")) == 6
    one = synapses("projections:\n  - {from: a, to: b, rule: fixed_probability, p: 0.5, "
                   "seed: 4}\n")
    assert one == synapses("projections:\n  - {from: a, to: b, rule: fixed_probability, "
                           "p: 0.5, seed: 4}\n")  # the seed fixes the draw
    assert synapses("projections:\n  - {from: a, to: b, rule: fixed_probability, p: 1}\n") \
        == synapses("projections:\n  - {from: a, to: b, rule: all_to_all}\n")
    assert synapses("synapses:\n  - {from: 'a[2]', to: 'c[0]', weight: 1}\n") == [
        ("a[2]", "c[0]", 1.0)]


def test_weights_from_matrix_files(tmp_path):
    m = np.array([[0.0, 1.5, 0.0], [2.0, 0.0, -1.0]])  # rows: the 2 targets, cols: 3 sources
    np.save(tmp_path / "w.npy", m)
    np.savetxt(tmp_path / "w.csv", m, delimiter=",")
    for f in ("w.npy", "w.csv"):
        net = tmp_path / f"n_{f}.yaml"
        net.write_text(HEAD + f"projections:\n  - {{from: a, to: c, weights: {f}, weight: 2}}\n")
        got = sorted((s.pre, s.post, s.weight.value) for s in load(net).resolved.synapses)
        assert got == [("a[0]", "c[1]", 4.0), ("a[1]", "c[0]", 3.0), ("a[2]", "c[1]", -2.0)]


@pytest.mark.parametrize("body,code,line", [
    ("projections:\n  - {from: a, to: c, rule: one_to_one}\n", "bad-value", 9),
    ("projections:\n  - {from: a, to: z, rule: all_to_all}\n", "unknown-neuron", 9),
    ("projections:\n  - {from: a, to: b, rule: fixed_probability, p: 2}\n", "bad-value", 9),
    ("projections:\n  - {from: a, to: b}\n", "bad-value", 9),
    ("projections:\n  - {from: a, to: b, rule: all_to_all, p: 0.5}\n", "bad-value", 9),
    ("projections:\n  - {from: a, to: c, weights: missing.npy}\n", "file-not-found", 9),
    ("projections:\n  - {from: a, to: c, weights: /etc/passwd}\n", "file-outside", 9),
    ("synapses:\n  - {from: a, to: 'b[1]', weight: 1}\n", "unknown-port", 9),
    ("synapses:\n  - {from: 'a[3]', to: 'b[1]', weight: 1}\n", "unknown-neuron", 9),
])
def test_projection_mistakes_are_located(body, code, line):
    with pytest.raises(ValueError) as exc:
        loads(HEAD + body)
    d = exc.value.diagnostics[0]
    assert (d.code, d.line) == (code, line), d


def test_a_bad_matrix_file_is_located(tmp_path):
    np.save(tmp_path / "w.npy", np.ones((3, 3)))
    (tmp_path / "obj.npy").write_bytes(b"\x93NUMPY" + b"\x00" * 50)
    for f, words in (("w.npy", "shape 3 x 3"), ("obj.npy", "")):
        net = tmp_path / "n.yaml"
        net.write_text(HEAD + f"projections:\n  - {{from: a, to: c, weights: {f}}}\n")
        with pytest.raises(ValueError) as exc:
            load(net)
        d = exc.value.diagnostics[0]
        assert d.code == "bad-matrix" and d.line == 9 and words in d.message


def test_a_huge_network_is_not_sent_to_graphviz(tmp_path, capsys):
    from netspec.cli import main
    p = tmp_path / "big.yaml"
    p.write_text(BIG.format(n=5000, p=7 / 5000))
    assert main(["render", str(p), "-o", str(tmp_path / "big.svg")]) == 1
    assert "too-large" in capsys.readouterr().err
    assert main(["render", str(p), "-o", str(tmp_path / "big.dot")]) == 0
