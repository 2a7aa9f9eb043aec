from setuptools import setup

setup(cffi_modules=["pyharness/_build_ffi.py:ffi_float", "pyharness/_build_ffi.py:ffi_soft", "pyharness/_build_ffi.py:ffi_double"])
