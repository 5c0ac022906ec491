"""saco installed as a Python user installs it, then used from there (ctest label
python-install):
- pip: a virtual environment with Debian's packages (``--system-site-packages``), then
  ``pip install --no-build-isolation .`` from the source tree, offline; ``import saco`` there
  plans, and the package's own tests (python/tests) pass against that install.
- scripts/install-python.sh: into SACO_PYTHON_TARGET=DIR, or into a virtual environment, checking
  the copy it installed.
Both reuse the module of this build (SACO_PYTHON_BUILD_DIR), so nothing is compiled again; the
test python_pip_build (-DSACO_TEST_PIP_BUILD=ON) runs pip's own CMake build instead.
"""

import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("SACO_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BUILD = os.environ.get("SACO_BUILD_DIR")  # unset: pip builds the module itself
TMP = Path(os.environ.get("SACO_TEST_TMP", "/tmp"))


def run(args, env=None, cwd=None, timeout=900):
    """Runs a command with a clean environment (no PYTHONPATH); CompletedProcess (text)."""
    base = {k: v for k, v in os.environ.items()
            if not k.startswith(("PYTHON", "PIP_", "SACO_", "VIRTUAL_ENV"))}
    base.update({"PIP_DISABLE_PIP_VERSION_CHECK": "1", "PIP_NO_INPUT": "1",
                 "PYTHONDONTWRITEBYTECODE": "1"})
    base.update(env or {})
    return subprocess.run([str(a) for a in args], env=base, cwd=cwd or TMP, capture_output=True,
                          text=True, timeout=timeout)


def ok(p):
    assert p.returncode == 0, f"{p.args}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    return p


def make_venv(folder, pip=True):
    args = [sys.executable, "-m", "venv", "--system-site-packages", folder]
    ok(run(args if pip else args + ["--without-pip"]))
    python = folder / "bin" / "python"
    site = ok(run([python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))"]))
    return python, Path(site.stdout.strip())


def backend_env():
    return {"SACO_PYTHON_BUILD_DIR": BUILD} if BUILD else {}


@pytest.fixture(scope="module")
def pip_venv(tmp_path_factory):
    """(python, site-packages) of a virtual environment saco was pip-installed into."""
    TMP.mkdir(parents=True, exist_ok=True)
    folder = tmp_path_factory.mktemp("pip") / "venv"
    python, site = make_venv(folder)
    # The user's command, with --no-index: a dependency missing from Debian fails at once.
    ok(run([folder / "bin" / "pip", "install", "--no-build-isolation", "--no-index", "."],
           env=backend_env(), cwd=SOURCE, timeout=3600))
    return python, site


def test_pip_installs_a_package_that_plans(pip_venv):
    python, site = pip_venv
    p = ok(run([python, "-c", "import saco, numpy as np\n"
                "m = saco.load_map('data/maps/paper/paper20_recon.txt')\n"
                "r = m.plan((0, 0), (19, 19), planner='astar')\n"
                "print(saco.__path__[0]); print(r.status, r.path.shape[1])\n"
                "print(saco.Map(np.zeros((3, 3))).plan((0, 0), (2, 2)).status)"], cwd=SOURCE))
    where, status, array = p.stdout.splitlines()
    assert Path(where) == site / "saco"
    assert status == "solved 2" and array == "solved"
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    for name in ("__init__.py", "distributed.py", "__init__.pyi", "_saco.pyi",
                 "distributed.pyi", "py.typed", "_saco" + suffix, "libsaco_plot.so"):
        assert (site / "saco" / name).is_file(), name
    shown = ok(run([python, "-m", "pip", "show", "saco"])).stdout
    assert "Name: saco" in shown and f"Location: {site}" in shown
    # The source tree is untouched by a build that reused this build's module.
    if BUILD:
        assert not (SOURCE / "saco.egg-info").exists()


def test_the_package_tests_pass_against_the_pip_install(pip_venv):
    python, site = pip_venv
    env = {"SACO_EXPECT_PACKAGE_DIR": str(site / "saco"), "SACO_SOURCE_DIR": str(SOURCE),
           "SACO_TEST_TMP": str(TMP / "installed_tests"), "MPLBACKEND": "Agg"}
    if os.environ.get("SACO_CLI"):
        env["SACO_CLI"] = os.environ["SACO_CLI"]
    p = run([python, "-m", "pytest", "-q", "-p", "no:cacheprovider", SOURCE / "python" / "tests"],
            env=env, cwd=TMP)
    assert p.returncode == 0, p.stdout[-8000:] + p.stderr[-4000:]
    assert " passed" in p.stdout.splitlines()[-1]


def install_script(env):
    return run(["bash", SOURCE / "scripts" / "install-python.sh"], env=env, cwd=TMP)


needs_build = pytest.mark.skipif(not BUILD, reason="SACO_BUILD_DIR is not set (ctest sets it)")


@needs_build
def test_install_script_into_a_target_checks_that_copy(tmp_path):
    target = tmp_path / "site"
    # Another copy (the build tree's) on PYTHONPATH must not be the one checked.
    p = ok(install_script({"SACO_PYTHON_TARGET": str(target), "SACO_PYTHON_BUILD_DIR": BUILD,
                           "PYTHONPATH": str(Path(BUILD) / "python")}))
    assert f"installed in {target / 'saco'} for " in p.stdout, p.stdout
    assert f"put {target} on PYTHONPATH" in p.stdout
    assert (target / "saco" / "py.typed").is_file()
    # Installed again: the previous copy is replaced, a stray file does not linger.
    (target / "saco" / "stray.py").write_text("")
    ok(install_script({"SACO_PYTHON_TARGET": str(target), "SACO_PYTHON_BUILD_DIR": BUILD}))
    assert not (target / "saco" / "stray.py").exists()


@needs_build
def test_install_script_into_a_venv_refuses_a_shadowed_copy(tmp_path):
    python, site = make_venv(tmp_path / "venv", pip=False)
    env = {"PYTHON": str(python), "SACO_PYTHON_BUILD_DIR": BUILD}
    p = ok(install_script(env))
    assert f"installed in {site / 'saco'} for " in p.stdout, p.stdout
    # A copy earlier on the path than the one installed: named, and the script fails.
    shadow = dict(env, PYTHONPATH=str(Path(BUILD) / "python"))
    p = install_script(shadow)
    assert p.returncode != 0
    assert f"saco was installed in {site / 'saco'}, but" in p.stderr, p.stderr
    assert str((Path(BUILD) / "python" / "saco").resolve()) in p.stderr
