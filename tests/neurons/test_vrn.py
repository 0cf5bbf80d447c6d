"""`vrn`: a compound type; it expands to 7 tanh neurons and never reaches the engine."""

from netspec.pipeline import loads


def test_expansion_names_and_ports():
    net = loads("netspec: 1\nname: v\nrate_hz: 15\nneurons:\n  - {id: V, type: vrn}\n"
                "  - {id: S, type: linear, bias: 1}\n"
                "synapses:\n  - {from: S, to: V.x, weight: 1.75}\n"
                "  - {from: S, to: V.y, weight: 1}\n")
    assert net.neurons == ("V.x", "V.y", "V.h1", "V.h2", "V.h3", "V.h4", "V", "S")
    assert {n.type for n in net.resolved.neurons if n.group == "V"} == {"tanh"}
    assert len(net.resolved.synapses) == 12 + 2
    assert "vrn" not in net.compile().types


def test_synapse_to_the_output_is_a_port_error():
    try:
        loads("netspec: 1\nname: v\nrate_hz: 15\nneurons:\n  - {id: V, type: vrn}\n"
              "  - {id: S, type: linear}\nsynapses:\n  - {from: S, to: V, weight: 1}\n")
    except ValueError as exc:
        (d,) = exc.diagnostics
        assert d.code == "unknown-port" and "'V.x' or 'V.y'" in d.message
    else:
        raise AssertionError("a synapse into a vrn's output was accepted")
