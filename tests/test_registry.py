"""The neuron-type registry: complete (a kernel or an expansion, a test file and a docs row
per type), strict about names, and tolerant of broken plugins."""

import re
from pathlib import Path

import numpy as np
import pytest

from netspec import neurons
from netspec.neurons import NeuronType, register

ROOT = Path(__file__).resolve().parent.parent
FORMAT_DOC = (ROOT / "docs" / "format.md").read_text()


@pytest.mark.parametrize("name", neurons.builtin_names())
def test_every_builtin_type_is_complete(name):
    """A kernel (forward or kernel) or an expansion, its own test file, a row in the docs."""
    t = neurons.get(name)
    cls = type(t)
    if t.compound:
        assert cls.expand is not NeuronType.expand
    else:
        assert cls.forward is not NeuronType.forward or cls.kernel is not NeuronType.kernel
    assert (ROOT / "tests" / "neurons" / f"test_{name}.py").is_file(), f"no test for {name}"
    assert re.search(rf"^\| `{name}` \|", FORMAT_DOC, re.M), f"docs/format.md lacks {name}"


def test_stateless_types_need_only_forward():
    class Cube(NeuronType):
        name = "cube_for_test"

        def forward(self, a, out):
            np.power(a, 3, out=out)

    t = Cube()
    a = np.array([[-2.0, 0.5]])
    t.kernel(None).before_clip(a, a, None, None)()  # the default kernel: forward in place
    np.testing.assert_array_equal(a, [[-8.0, 0.125]])
    assert t.reference_step(2.0, {}, {}, 0.1) == 8.0
    np.testing.assert_array_equal(t.steady(np.array([3.0]), {}), [27.0])


def test_register_refuses_what_is_not_a_type():
    class Nameless(NeuronType):
        def forward(self, a, out):
            pass

    class NoKernel(NeuronType):
        name = "no_kernel_for_test"

    class Tanh2(NeuronType):
        name = "tanh"

        def forward(self, a, out):
            pass

    with pytest.raises(ValueError, match="needs a `name`"):
        register(Nameless)
    with pytest.raises(TypeError, match="neither forward"):
        register(NoKernel)
    with pytest.raises(ValueError, match="registered twice"):
        register(Tanh2)
    with pytest.raises(TypeError):
        register(object)
    assert "no_kernel_for_test" not in neurons.names()


def test_the_field_example_of_extending_md_works():
    """docs/extending.md's scaled_tanh: registered, used from YAML with an expression field,
    stepped singly and batched with a per-copy gain, against its scalar reference."""
    import math

    from netspec.engine import Engine
    from netspec.pipeline import loads
    text = (ROOT / "docs" / "extending.md").read_text()
    block = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S)
                 if "class ScaledTanh" in b)
    if "scaled_tanh" not in neurons.names():
        exec(compile(block, "docs/extending.md", "exec"), {})  # the docs' own code
    net = loads("netspec: 1\nname: s\nrate_hz: 10\nparameters: {k: 4}\nneurons:\n"
                "  - {id: x, type: scaled_tanh, gain: 0.5 * k}\n").compile()
    out = Engine(net).run(2, inputs={"x": 0.3})["x"]
    assert out[1] == pytest.approx(math.tanh(2.0 * 0.3), rel=1e-15)
    batched = Engine(net, batch=2, params={"k": [4.0, 1.0]}).run(2, inputs={"x": 0.3})["x"]
    assert list(batched[1]) == pytest.approx([math.tanh(2.0 * 0.3), math.tanh(0.5 * 0.3)],
                                             rel=1e-15)
