"""netspec: declarative neural-network controllers for legged robots.

Stages, one module each, imports pointing forward only:
source -> spec -> resolve -> graph -> compile -> engine (-> adapters); `load` runs the chain,
`cli` is the command line on top.
"""

__version__ = "0.1.0"
