"""The Python module dkf (docs/python.md) for the tools that use the library through it.

import_dkf() returns the module: from PYTHONPATH if it is there, else from the build folder of this
checkout (build/python, or $DKF_BUILD_DIR/python). Without a built module the tool stops with a
message that says how to build it.
"""
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def import_dkf(tool):
    try:
        import dkf  # noqa: F401  (PYTHONPATH, or an installed wheel)
        return dkf
    except ImportError:
        pass
    build = pathlib.Path(os.environ.get("DKF_BUILD_DIR", ROOT / "build")) / "python"
    if build.is_dir():
        sys.path.insert(0, str(build))
        try:
            import dkf  # noqa: F811
            return dkf
        except ImportError as e:
            detail = f" ({e})"
    else:
        detail = ""
    sys.exit(f"{tool}: needs the Python module dkf, not found on PYTHONPATH nor in {build}{detail}.\n"
             f"Build it with: cmake --build build --target dkf_python (needs pybind11-dev and python3-dev; "
             f"docs/python.md), or set PYTHONPATH to the folder holding dkf*.so.")
