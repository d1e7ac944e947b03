#!/usr/bin/python3
"""The API references build without warnings: Doxygen on the facade header writes an empty
warning log and the index page; the same configuration on a header with one undocumented
function warns (the negative control); every public name of the Python module has a
docstring, and pydoc writes its page.

Usage: check_docs.py DOXYGEN DOXYFILE DOCS_OUT [PYTHON_MODULE_DIR]
"""
import os
import subprocess
import sys
import tempfile
from pathlib import Path

doxygen, doxyfile, out = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
module_dir = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] else None


def doxygen_warnings(config_text, where):
    where.mkdir(parents=True, exist_ok=True)
    (where / "Doxyfile").write_text(config_text)
    r = subprocess.run([doxygen, str(where / "Doxyfile")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def with_output(text, o, input_file=None):
    lines = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        if key == "OUTPUT_DIRECTORY":
            line = f"OUTPUT_DIRECTORY = {o}"
        elif key == "WARN_LOGFILE":
            line = f"WARN_LOGFILE = {o}/warnings.log"
        elif key == "INPUT" and input_file:
            line = f"INPUT = {input_file}"
        lines.append(line)
    return "\n".join(lines) + "\n"


config = doxyfile.read_text()
with tempfile.TemporaryDirectory() as tmp:
    tmp = Path(tmp)
    real = tmp / "real"
    doxygen_warnings(with_output(config, real), real)
    log = (real / "warnings.log").read_text()
    assert log.strip() == "", "Doxygen warns on the facade header:\n" + log
    assert (real / "html" / "index.html").exists()
    assert (real / "html" / "classrockdem_1_1SimulationHandle.html").exists()
    # negative control: an undocumented function is warned about
    bad = tmp / "undocumented.hpp"
    bad.write_text("/// @file undocumented.hpp\n/// @brief A header.\n#pragma once\nint f(int x);\n")
    ctl = tmp / "control"
    doxygen_warnings(with_output(config, ctl, bad), ctl)
    assert "is not documented" in (ctl / "warnings.log").read_text(), "the control did not warn"
print("C++ reference: no warnings on rockdem/rockdem.hpp; an undocumented function warns")

if module_dir:
    sys.path.insert(0, module_dir)
    import rockdem

    def described(obj, name):
        """Whether obj's docstring says something beyond the signature pybind11 writes."""
        doc = (getattr(obj, "__doc__", "") or "").strip()
        lines = [l for l in doc.splitlines() if l.strip() and not l.startswith(f"{name}(")
                 and not l.lstrip().startswith(("Overloaded function", "1. ", "2. "))]
        return bool(lines)

    missing = []
    for name in dir(rockdem):
        if name.startswith("_"):
            continue
        obj = getattr(rockdem, name)
        if callable(obj) and not described(obj, name):
            missing.append(name)
        if isinstance(obj, type) and obj.__module__ == "rockdem":
            for m, v in vars(obj).items():
                if not m.startswith("_") and (callable(v) or isinstance(v, property)) and not described(v, m):
                    missing.append(f"{name}.{m}")
    assert not missing, f"without a docstring: {missing}"
    with tempfile.TemporaryDirectory() as tmp:
        r = subprocess.run([sys.executable, "-m", "pydoc", "-w", "rockdem"], cwd=tmp, capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=module_dir))
        assert r.returncode == 0 and (Path(tmp) / "rockdem.html").exists(), r.stdout + r.stderr
        assert "read_run" in (Path(tmp) / "rockdem.html").read_text()
    print("Python reference: every public name has a docstring; pydoc wrote rockdem.html")
