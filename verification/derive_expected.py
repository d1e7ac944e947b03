#!/usr/bin/env python3
"""Derive the expected values of every verification case.

Each case's derivation is its folder's derive.py, beside the expected.json it writes: the
formulas of the case's README evaluated with numpy, independently of the library (what the
derivations share is verification/common/derivation.py). This runs them all, in case order.
Run it after changing a formula or a parameter:  /usr/bin/python3 verification/derive_expected.py
(one case: /usr/bin/python3 verification/NN_name/derive.py).
"""
import glob
import os
import runpy

HERE = os.path.dirname(os.path.abspath(__file__))

if __name__ == "__main__":
    for path in sorted(glob.glob(os.path.join(HERE, "[0-9][0-9]_*", "derive.py"))):
        runpy.run_path(path, run_name="__main__")
