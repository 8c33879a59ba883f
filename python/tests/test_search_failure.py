"""A Python search that fails keeps its evaluations and cites no deleted
file (issue 18 item 7): the bracket error carries the tables on .tables, and
names runs.csv only when that file stays (out given)."""
import os
import re

import numpy as np
import pytest

import snakesim

SHORT = {"run.duration": 0.5, "robot.links": 5}
# forward velocity rises with alpha over this narrow range: no interior maximum
NO_BRACKET = (0.1, 0.3)


def _paths_in(message):
    return re.findall(r"(/[^\s;()]+)", message)


def test_failed_search_in_a_temporary_folder_keeps_its_evaluations(demo_path):
    with pytest.raises(snakesim.InputError) as info:
        snakesim.search(demo_path, key="gait.alpha", bracket=NO_BRACKET, maximise="forward_velocity_m_per_s",
                        set=SHORT)
    e = info.value
    assert e.file == "--bracket" and "does not bracket an interior maximum" in str(e)
    runs = e.tables["runs"]
    assert len(runs["gait.alpha"]) == 4 and runs["completed"].all()
    assert np.isfinite(runs["forward_velocity_m_per_s"]).all()
    assert "4 evaluations are in this exception's .tables['runs']" in str(e)
    # no path in the message: the temporary folder is gone
    assert _paths_in(str(e)) == [], str(e)
    assert e.tables["status"]["bracketed"] is False


def test_failed_search_in_a_given_folder_cites_its_runs_csv(demo_path, tmp_path):
    out = tmp_path / "search"
    with pytest.raises(snakesim.InputError) as info:
        snakesim.search(demo_path, key="gait.alpha", bracket=NO_BRACKET, maximise="forward_velocity_m_per_s",
                        set=SHORT, out=out)
    e = info.value
    cited = _paths_in(str(e))
    assert cited == [str(out / "runs.csv")] and os.path.exists(cited[0]), str(e)
    assert len(e.tables["runs"]["gait.alpha"]) == 4 and e.tables.folder == str(out)
