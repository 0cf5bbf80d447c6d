"""An example netspec plugin: one neuron type, found through the `netspec.neuron_types`
entry point declared in this folder's pyproject.toml."""
