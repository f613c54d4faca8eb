"""`pip install --no-build-isolation .` from a clone into a fresh venv, as docs/python.md says.

The venv is made with --system-site-packages (numpy, pandas from Debian) and
nothing of the build tree is on its path: the package must come from pip.
With PTV_PIP_REUSE_BUILD set (the default ctest test) setup.py builds the
target ptv_python in that already configured build folder instead of a fresh
one, so the test takes seconds; without it (label validation) pip runs the
whole CMake build of the clone.
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import SOURCE
from test_docs_example import example_code

PYTHON = os.environ.get("PTV_PYTHON", sys.executable)


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON") and k != "PTV_CMAKE_BUILD_DIR"}
    env.update(extra)
    return env


def clone(dest):
    """The files a clone of the working copy has (tracked, plus new files not ignored)."""
    files = subprocess.run(["git", "-C", str(SOURCE), "ls-files", "-co", "--exclude-standard", "-z"],
                           check=True, capture_output=True).stdout.decode().split("\0")
    for name in filter(None, files):
        src = SOURCE / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)


def run(cmd, **kw):
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert p.returncode == 0, "%s failed (%d):\n%s\n%s" % (cmd, p.returncode, p.stdout[-3000:], p.stderr[-3000:])
    return p


def test_pip_install_into_a_fresh_venv(tmp_path):
    src = tmp_path / "libptv"
    clone(src)
    venv = tmp_path / "venv"
    run([PYTHON, "-m", "venv", "--system-site-packages", venv])
    py = venv / "bin" / "python"
    reuse = os.environ.get("PTV_PIP_REUSE_BUILD")
    env = clean_env(**({"PTV_CMAKE_BUILD_DIR": reuse} if reuse else {}))
    run([py, "-m", "pip", "install", "--no-build-isolation", "--no-index", "-q", src], env=env, cwd=tmp_path)

    work = tmp_path / "work"  # not the clone: `import ptv` must find the installed package
    work.mkdir()
    p = run([py, "-c", "import importlib.metadata as m, ptv; print(ptv.__version__, m.version('ptv'), ptv.__file__)"],
            env=clean_env(), cwd=work)
    version, metadata_version, location = p.stdout.split()
    expected = re.search(r"project\(libptv VERSION ([0-9.]+)", (SOURCE / "CMakeLists.txt").read_text()).group(1)
    assert version == metadata_version == expected
    assert Path(location).resolve().is_relative_to(venv.resolve()), location

    # docs/python.md's example, run by the venv's Python from the installed package.
    (work / "sample_data").symlink_to(SOURCE / "sample_data")
    (work / "example.py").write_text(example_code())
    p = run([py, "example.py"], env=clean_env(), cwd=work)
    assert "track points" in p.stdout and "phi = " in p.stdout, p.stdout
