"""Under a host's decimal-comma locale (locale.setlocale), saco reads and writes numbers as
under "C": parameters arrive as given, bench summaries keep their '.' and their columns."""

import csv
import io
import locale
import re

import pytest

import saco
from conftest import PAPER20

CANDIDATES = ["de_DE.UTF-8", "de_DE.utf8", "de_DE", "fr_FR.UTF-8", "nl_NL.UTF-8",
              "it_IT.UTF-8", "es_ES.UTF-8", "ru_RU.UTF-8"]


@pytest.fixture
def comma_locale():
    """Switches the process to a decimal-comma locale for the test; skips without one."""
    saved = locale.setlocale(locale.LC_ALL)
    for name in CANDIDATES:
        try:
            locale.setlocale(locale.LC_ALL, name)
        except locale.Error:
            continue
        if locale.localeconv()["decimal_point"] == ",":
            break
        locale.setlocale(locale.LC_ALL, saved)
    else:
        pytest.skip("no decimal-comma locale is installed (scripts/deps.sh generates "
                    "de_DE.UTF-8 with localedef)")
    yield name
    locale.setlocale(locale.LC_ALL, saved)


def plan(m):
    return m.plan((0, 0), (19, 19), planner="aco", seed=3,
                  params={"rho": 0.3, "alpha": 1.5, "ants": 20, "iterations": 30})


def test_real_params_are_read_as_given(comma_locale):
    m = saco.load_map(str(PAPER20))
    under_comma = plan(m)
    assert locale.localeconv()["decimal_point"] == ","
    locale.setlocale(locale.LC_ALL, "C")
    under_c = plan(m)
    assert under_comma.status == under_c.status
    assert under_comma.path.tolist() == under_c.path.tolist()
    assert under_comma.metrics == under_c.metrics


def request():
    return {
        "schema_version": 1,
        "name": "locale",
        "planners": ["astar", {"planner": "aco", "label": "ACO",
                               "params": {"ants": 6, "iterations": 8, "rho": 0.3}}],
        "maps": [{"file": str(PAPER20), "label": "paper20",
                  "problems": [{"id": "diag", "start": [0, 0], "goal": [19, 19]}]}],
        "seeds": {"base": 1, "count": 3},
        "outputs": {"pictures": False},
    }


def test_bench_summaries_keep_points_and_columns(comma_locale, tmp_path):
    result = saco.bench(request(), tmp_path / "de", threads=1)
    assert result["complete"]
    md = (tmp_path / "de" / "summary.md").read_text()
    assert md == result["summary_markdown"]
    # Cells as (x,y) are the only digits around a comma; no number has a decimal comma.
    assert not re.search(r"\d,\d", re.sub(r"\(\d+,\d+\)", "", md)), md
    rows = list(csv.reader(io.StringIO((tmp_path / "de" / "summary.csv").read_text())))
    assert len(rows) >= 3
    assert {len(r) for r in rows} == {len(rows[0])}, rows
