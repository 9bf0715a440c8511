"""`make python-install` (what `make install` runs) puts a package that
imports on its own, outside the build tree, into PREFIX's site directory."""
import os
import subprocess
import sys
from pathlib import Path

from conftest import BUILD

REPO = Path(__file__).resolve().parents[2]


def test_installed_package_imports_outside_the_build_tree(tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith("MAKE") and k != "MFLAGS"}
    r = subprocess.run(["make", "-s", "-C", str(REPO), "python-install", f"BUILD={os.path.abspath(BUILD)}",
                        "PREFIX=/usr/local", f"DESTDIR={tmp_path}"], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    site = tmp_path / f"usr/local/lib/python{sys.version_info[0]}.{sys.version_info[1]}/dist-packages"
    assert (site / "subshade" / "__init__.py").is_file()
    env.pop("PYTHONPATH", None)
    code = "import subshade; m = subshade.Mesh.default(); print(subshade.__file__, subshade.shade(m).levels)"
    r = subprocess.run(["/usr/bin/python3", "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       env={**env, "PYTHONPATH": str(site)})
    assert r.returncode == 0, r.stderr
    file, levels = r.stdout.split()
    assert file.startswith(str(site)) and levels == "3"
