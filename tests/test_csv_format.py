"""The runtime's fast number formatter prints exactly what printf prints."""
from __future__ import annotations

import subprocess

from dynco.compiler.build import runtime_dir
from tests.conftest import REPO


def test_formatter_matches_printf_to_the_byte(tmp_path):
    exe = tmp_path / "test_csv_format"
    subprocess.run(["cc", "-O2", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror",
                    f"-I{runtime_dir()}", str(REPO / "tests" / "c" / "test_csv_format.c"),
                    str(runtime_dir() / "dy_csv.c"), "-lm", "-o", str(exe)], check=True)
    done = subprocess.run([str(exe), "20000"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:]
    assert done.stdout.strip().endswith("failed 0")
