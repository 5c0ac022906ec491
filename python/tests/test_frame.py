"""A map origin's yaw must be finite and within [-1e6, 1e6] rad (a huge one once hung the yaw
normalisation for good): refused with the argument or the yaml key named. Each case runs in a
child process with a timeout, so a regression fails instead of hanging the suite."""

import subprocess
import sys
import textwrap

import pytest

from conftest import PAPER20, SOURCE_DIR

ROS_HUGE_YAW = SOURCE_DIR / "tests" / "data" / "cli_bad" / "ros_huge_yaw.yaml"


def run(code):
    """Runs `code` (with saco imported) in a child Python; its stdout, stripped."""
    p = subprocess.run([sys.executable, "-c", "import saco\n" + textwrap.dedent(code)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    return p.stdout.strip()


@pytest.mark.parametrize("origin", ["(0, 0, 1e300)", "(0, 0, -1e300)", "(0, 0, 1000001.0)",
                                    "(0, 0, float('nan'))", "(0, 0, float('inf'))"])
def test_huge_or_non_finite_origin_yaw_is_refused(origin):
    out = run(f"""
        import numpy as np
        for make in (lambda: saco.load_map({str(PAPER20)!r}, resolution=0.5, origin={origin}),
                     lambda: saco.Map(np.zeros((4, 4)), resolution=0.5, origin={origin})):
            try:
                m = make()
                print("accepted", m.plan((0, 0), (3, 3)).status)
            except saco.ConfigError as e:
                print("refused:", e)
        """)
    lines = out.splitlines()
    assert len(lines) == 2 and all(line.startswith("refused: origin") for line in lines), out
    assert all("yaw" in line for line in lines), out


def test_origin_yaw_at_the_limit_plans():
    out = run(f"""
        m = saco.load_map({str(PAPER20)!r}, resolution=0.5, origin=(0, 0, -1e6))
        print(m.plan((0, 0), (19, 19)).status)
        """)
    assert out == "solved"


def test_ros_yaml_with_a_huge_yaw_is_a_parse_error_naming_the_key():
    out = run(f"""
        try:
            saco.load_map({str(ROS_HUGE_YAW)!r})
        except saco.ParseError as e:
            print(e.line, e)
        """)
    assert out.startswith("4 ") and "ros_huge_yaw.yaml:4: origin yaw 1e+300" in out, out
