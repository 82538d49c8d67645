"""The one compiled part: the TSP engine's inner loop (app/solve/_tourc.c). Everything else is in
pyproject.toml. `optional=True`: without a C compiler the install still succeeds and the engine runs its
pure-Python moves instead."""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension("app.solve._tourc", sources=["app/solve/_tourc.c"], extra_compile_args=["-O3"], optional=True)
    ]
)
