"""Layering contract (docs/development.md): kernels never import the model, I/O or CLI layers."""
import ast
import subprocess
import sys
from pathlib import Path

import collsim

KERNELS = Path(collsim.__file__).parent / "kernels"
ALLOWED_TOP = {"math", "numpy", "numba", "hashlib", "os", "pathlib", "shutil"}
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


PACKAGE = Path(collsim.__file__).parent
#: arrays the kernels address by named slots (kernels/layout.py): states, scratch, tables, wrenches
SLOT_ARRAYS = ("y", "dydt", "wk", "held", "out", "mom", "mom_extra", "wrench", "dn", "gg", "grid", "diag", "Rs",
               "cs", "trk", "row", "ws", "case", "cp", "sa", "sb", "osc", "ss", "vec", "s")


def test_no_function_in_the_package_is_longer_than_80_lines():
    long = [f"{p.relative_to(PACKAGE)}:{n.lineno} {n.name} ({n.end_lineno - n.lineno + 1} lines)"
            for p in sorted(PACKAGE.rglob("*.py")) for n in ast.walk(ast.parse(p.read_text()))
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > 80]
    assert not long, long


def _literal(index) -> bool:
    """A bare integer (3), a slice with integer bounds (0:6) or a tuple holding one ((2, 1))."""
    parts = index.elts if isinstance(index, ast.Tuple) else [index]
    for p in parts:
        bounds = [p.lower, p.upper] if isinstance(p, ast.Slice) else [p]
        if any(isinstance(b, ast.Constant) and isinstance(b.value, int) for b in bounds):
            return True
    return False


def test_kernels_address_states_scratch_and_tables_by_named_slots_only():
    """`y[3]`, `wk[0:6]`, `case[2]`: a literal index into a slotted array or the case/work tuples
    (a named slot plus a vector component, `gg[GG_O + 1]`, is fine)."""
    bad = []
    for path in sorted(KERNELS.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id in SLOT_ARRAYS
                    and _literal(node.slice)):
                bad.append(f"{path.name}:{node.lineno} {ast.unparse(node)}")
    assert not bad, bad


def test_a_borrowed_array_is_the_array_itself_without_a_reference_count():
    """``_jit.borrow`` (the column loop's arrays): reads and writes go to the array's own data, and the
    array's reference count is the same after a call that borrowed it many times."""
    import sys

    import numpy as np

    from collsim.kernels._jit import borrow, jit

    @jit(cache=False)
    def fill(a, n):
        b = borrow(a)
        acc = 0.0
        for k in range(n):
            c = borrow(b)
            c[k % a.shape[0]] += 1.0
            acc += c[0]
        return acc

    a = np.zeros(4)
    before = sys.getrefcount(a)
    fill(a, 10)
    assert a.tolist() == [3.0, 3.0, 2.0, 2.0]
    assert fill(a, 1) == 4.0
    assert sys.getrefcount(a) == before
