"""The runtime's serial vector operations (runtime_c/dy_nvector.c) give SUNDIALS' own
results bit for bit (tests/c/vector_ops.c), so replacing the unoptimised library's changes
no trajectory."""
from __future__ import annotations

import subprocess

from dynco.compiler.build import C_FLAGS, compiler, find_sundials
from tests.conftest import REPO


def test_the_fast_vector_operations_give_sundials_bits(tmp_path):
    sundials = find_sundials()
    executable = tmp_path / "vector_ops"
    subprocess.run([compiler(), *C_FLAGS, *sundials.compile_args(), f"-I{REPO / 'runtime_c'}",
                    str(REPO / "tests" / "c" / "vector_ops.c"),
                    str(REPO / "runtime_c" / "dy_nvector.c"), *sundials.link_args(),
                    "-o", str(executable)], check=True)
    done = subprocess.run([str(executable)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout
