"""What the command-line tests share: the binary, the paper's case A, a work folder (from the
command line: ROCKDEM CASE_A_TOML WORKDIR), a small fracturing block, and byte comparisons."""
import hashlib
import os
import re
import subprocess
import sys
from pathlib import Path

ROCKDEM, CASE_A, WORK = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])


def edit(text, old, new):
    """Replace the whole line that starts with `old` (comment included) by `new`."""
    out, n = re.subn(rf"^{re.escape(old)}.*$", lambda _: new, text, count=1, flags=re.M)
    assert n == 1, old
    return out


def small_case(path, **changes):
    """A 5 x 5 x 11 block with weak bonds so that it fractures within 8000 steps. `changes`
    replace values of keys (each must be in the file; checkpoint_every is, at its default)."""
    t = CASE_A.read_text()
    t = re.sub(r"^(sample_every = .*)$", r"\1\ncheckpoint_every = 10000", t, count=1, flags=re.M)
    t = re.sub(r"^grid = .*$", "grid = [5, 5, 11]", t, flags=re.M)
    t = re.sub(r"^cohesion = .*$", "cohesion = 5.0", t, flags=re.M)
    t = re.sub(r"^final_strain = .*$", "final_strain = 0.0008", t, flags=re.M)
    t = re.sub(r"^snapshot_strains = .*$", "snapshot_strains = [0.0002, 0.0005]", t, flags=re.M)
    t = re.sub(r"^snapshot_broken = .*$", "snapshot_broken = [0.05, 0.3]", t, flags=re.M)
    for k, v in changes.items():
        t, n = re.subn(rf"^{k} = .*$", f"{k} = {v}", t, flags=re.M)
        assert n == 1, k
    path.write_text(t)
    return path


def run(*args, **kw):
    return subprocess.run([ROCKDEM, *map(str, args)], capture_output=True, text=True, **kw)


def same_outputs(a, b):
    """Every file byte for byte; summary.json without its wall-clock, thread-count, process-count
    and kernel lines."""
    names_a, names_b = sorted(os.listdir(a)), sorted(os.listdir(b))
    if names_a != names_b:
        return f"different files: {names_a} vs {names_b}"
    for n in names_a:
        x, y = (Path(a) / n).read_bytes(), (Path(b) / n).read_bytes()
        if n == "summary.json":
            strip = lambda s: re.sub(rb'\n  "(wall_seconds|threads|processes|kernel)": [^\n]*', b"", s)
            x, y = strip(x), strip(y)
        if x != y:
            return f"{n} differs"
    return None


def folder_digest(path):
    """Names, sizes, modes and bytes of everything under `path` (or of the file itself)."""
    h = hashlib.sha256()
    path = Path(path)
    for p in sorted([path, *path.rglob("*")]) if path.is_dir() else [path]:
        st = p.lstat()
        h.update(f"{p.relative_to(path.parent)}|{st.st_mode}|{st.st_size}\n".encode())
        if p.is_file() and not p.is_symlink():
            h.update(p.read_bytes())
    return h.hexdigest()
