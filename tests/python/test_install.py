"""cmake --install to a prefix: the installed package imports and meshes with the build tree out of
sight, and adapt finds the installed tools (PREFIX/bin)."""
import os
import subprocess
import sys
import sysconfig

from conftest import BINARY_DIR


def test_installed_package(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BINARY_DIR, "--prefix", str(prefix)], check=True, stdout=subprocess.DEVNULL)
    site = [os.path.join(root) for root, dirs, files in os.walk(prefix) if "offsetmesh" in dirs and root.endswith("site-packages")]
    assert len(site) == 1, f"one site-packages folder holds the package: {site}"
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": site[0], "HOME": str(tmp_path)}
    code = ("import offsetmesh, os\n"
            "assert offsetmesh.__file__.startswith(%r), offsetmesh.__file__\n"
            "r = offsetmesh.triangulate([[0, 0], [1, 0], [1, 1], [0, 1]], boundary_resolution=10)\n"
            "a = offsetmesh.adapt({'vertices': [[0, 0], [1, 0], [1, 1], [0, 1]]}, boundary_resolution=10)\n"
            "assert a['report']['iterations'][-1]['triangles'] == len(r['triangles'])\n"
            "print(len(r['triangles']))\n") % str(prefix)
    p = subprocess.run([sys.executable, "-c", code], env=env, cwd=str(tmp_path), stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    assert p.returncode == 0, p.stderr
    assert int(p.stdout) > 50
