"""Layering contract (docs/development.md): kernels never import the model, I/O or CLI layers."""
import ast
import subprocess
import sys
from pathlib import Path

import collsim

KERNELS = Path(collsim.__file__).parent / "kernels"
ALLOWED_TOP = {"math", "numpy", "numba", "hashlib", "os", "pathlib"}
FORBIDDEN = ("collsim.model", "collsim.io", "collsim.cli", "collsim.pack", "collsim.single", "collsim.hydro",
             "pyarrow", "click", "tomllib", "pandas")


def test_kernel_sources_import_only_numerics_and_each_other():
    for path in sorted(KERNELS.glob("*.py")):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    assert alias.name.split(".")[0] in ALLOWED_TOP, f"{path.name} imports {alias.name}"
            elif isinstance(node, ast.ImportFrom):
                if node.level == 0:
                    assert node.module.split(".")[0] in ALLOWED_TOP, f"{path.name} imports {node.module}"
                else:
                    assert node.level == 1, f"{path.name} reaches out of collsim.kernels"


def test_importing_the_kernels_loads_no_upper_layer():
    code = ("import sys, collsim.kernels.batch, collsim.kernels.case; "
            f"bad = [m for m in sys.modules if m.startswith({FORBIDDEN!r})]; print(bad); sys.exit(1 if bad else 0)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
