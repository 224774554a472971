"""bauv: model and fly a thunniform biomimetic AUV (Algarín-Pinto et al., Electronics 2022).

The package is layered, one direction only (checked by ``tests/test_architecture.py``):
``config`` -> ``hull`` -> ``coefficients`` -> ``dynamics`` -> ``propulsion`` -> ``simulation``
-> ``guidance`` -> ``metrics`` -> ``io`` -> ``figures`` -> ``cli``.
"""

__version__ = "0.1.0"
