import numpy as np

from netspec.neurons import NeuronType


class Softsign(NeuronType):
    name = "softsign"

    def forward(self, a: np.ndarray, out: np.ndarray) -> None:   # out = f(a), any shape
        np.divide(a, 1.0 + np.abs(a), out=out)
