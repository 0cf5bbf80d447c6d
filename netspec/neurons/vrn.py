"""`vrn`: the velocity regulating network, a 2-4-1 tanh multiplier of its inputs x and y.

Manoonpong, Pasemann & Woergoetter 2008; controller.md section 3. A compound type: the language
stage expands neuron `ID` into 7 tanh neurons, `ID.x`, `ID.y` (the inputs synapses go to),
`ID.h1`..`ID.h4` and the output `ID`, wired as

    h1 = tanh(W x + W y + B)   h2 = tanh(-W x - W y + B)
    h3 = tanh(W x - W y + B)   h4 = tanh(-W x + W y + B)
    ID = tanh(w (h1 + h2 - h3 - h4) + bias)

so the engine never sees it. The shipped module networks/modules/vrn.yaml is the same network.
"""

from __future__ import annotations

from . import Expansion, Field, NeuronType, register

_SIGNS = {"h1": (1, 1), "h2": (-1, -1), "h3": (1, -1), "h4": (-1, 1)}
_OUT = {"h1": 1, "h2": 1, "h3": -1, "h4": -1}


@register
class Vrn(NeuronType):
    name = "vrn"
    description = ("the velocity regulating network, a 2-4-1 tanh multiplier: expands to "
                   "`ID.x`, `ID.y`, `ID.h1`-`ID.h4` and the output `ID`; synapses go to `ID.x` "
                   "and `ID.y`")
    compound = True
    fields = (
        Field("hidden_weight", 1.7246, "input -> hidden weight magnitude W"),
        Field("hidden_bias", -2.48285, "hidden bias B"),
        Field("output_weight", 0.5, "hidden -> output weight magnitude w"),
    )

    def expand(self, values, bias):
        w, b, ow = values["hidden_weight"], values["hidden_bias"], values["output_weight"]
        zero = type(bias).of(0.0)
        neurons = [("x", "tanh", zero, {}), ("y", "tanh", zero, {})]
        neurons += [(h, "tanh", b, {}) for h in _SIGNS]
        neurons.append(("", "tanh", bias, {}))
        synapses = []
        for h, (sx, sy) in _SIGNS.items():
            synapses.append(("x", h, w if sx > 0 else -w))
            synapses.append(("y", h, w if sy > 0 else -w))
        for h, sign in _OUT.items():
            synapses.append((h, "", ow if sign > 0 else -ow))
        return Expansion(tuple(neurons), tuple(synapses), targets=("x", "y"))
