"""The compiled parts: the TSP engine's inner loop (app/solve/_tourc.c) and the fleet search's
(app/solve/_fleetc.c). Everything else is in pyproject.toml. `optional=True`: without a C compiler the install
still succeeds and each engine runs its pure-Python moves instead."""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension("app.solve._tourc", sources=["app/solve/_tourc.c"], extra_compile_args=["-O3"], optional=True),
        Extension("app.solve._fleetc", sources=["app/solve/_fleetc.c"], extra_compile_args=["-O3"], optional=True),
    ]
)
