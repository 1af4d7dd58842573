"""atheris harness for the URDF loader: any bytes as a URDF file → an asset or an AssetError.

Run: make fuzz   (or: python tests/fuzz/fuzz_urdf.py -atheris_runs=5000 tests/fuzz/corpus/urdf)
"""

from __future__ import annotations

import os
import sys
import tempfile
import warnings

import atheris

with atheris.instrument_imports():
    from artlang_warp.asset import load_asset
    from artlang_warp.errors import AssetError

_DIR = tempfile.mkdtemp(prefix="artlang-fuzz-")
_PATH = os.path.join(_DIR, "robot.urdf")


def TestOneInput(data: bytes) -> None:  # noqa: N802 - atheris API
    with open(_PATH, "wb") as f:
        f.write(data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            load_asset(_PATH)
        except AssetError:
            return


if __name__ == "__main__":
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()
