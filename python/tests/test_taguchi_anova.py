"""The Taguchi ANOVA against an independent one (issue 18 item 1): an
ordinary least-squares fit with the factors as categorical variables
(statsmodels, Debian python3-statsmodels; anova_lm type II) on the distinct
parameter sets of the design, read from design.csv and deduplicated here.
A deterministic simulation has no replicates, so a run of the array that
repeats an earlier run's parameter set is one observation, not two.

Cases: the README's example (paper002_coulomb.yaml, K_n x alpha, 2 s runs)
on the array snakesim picks, L8(4^1 2^4), and on L32 forced (32 runs, 8
distinct cases); paper 002's own L32 study of four factors (2 s runs);
pooling (--pool); a saturated design (no F or p)."""
import math

import numpy as np
import pytest

import snakesim

sm = pytest.importorskip("statsmodels.formula.api", reason="needs Debian python3-statsmodels (scripts/setup.sh)")
from statsmodels.stats.anova import anova_lm  # noqa: E402

pandas = pytest.importorskip("pandas")

# independent implementations in double: SS of O(1..100), F and p through different algorithms
REL = 1e-9
SHORT = {"run.duration": 2}
RESPONSE = "energy_per_distance_J_per_m"
README_FACTORS = {"gait.K_n": [1, 2], "gait.alpha": [0.4, 0.5, 0.6, 0.7]}
PAPER002_FACTORS = {"gait.K_n": [1, 2], "robot.link_length": [0.08, 0.10, 0.12, 0.14],
                    "robot.link_mass": [0.10, 0.12, 0.14, 0.16], "gait.alpha": [0.4, 0.5, 0.6, 0.7]}


def close(a, b, rel=REL, floor=0.0):
    return abs(a - b) <= rel * max(abs(a), abs(b)) + floor


def distinct_cases(res, factors):
    """design.csv's runs, one per distinct parameter set; checks that repeated
    runs carry the same response (deterministic)."""
    d = res.to_pandas("design")
    cols = list(factors)
    for _, g in d.groupby(cols):
        assert g[RESPONSE].nunique() == 1 and g["sn_dB"].nunique() == 1
    return d.drop_duplicates(cols).reset_index(drop=True)


def statsmodels_anova(cases, factors, y, pool=()):
    """Type II ANOVA of y ~ C(f1) + C(f2) + ... over the cases; pooled factors left out of the model."""
    names = {k: f"x{i}" for i, k in enumerate(factors)}
    data = pandas.DataFrame({names[k]: cases[k].astype(str) for k in factors})
    data["y"] = cases[y].to_numpy(dtype=float)
    kept = [k for k in factors if k not in pool]
    fit = sm.ols("y ~ " + " + ".join(f"C({names[k]})" for k in kept), data=data).fit()
    table = anova_lm(fit, typ=2)
    out = {k: table.loc[f"C({names[k]})"] for k in kept}
    out["error"] = table.loc["Residual"]
    return out, float(((data["y"] - data["y"].mean()) ** 2).sum())


def snakesim_rows(res, analysis):
    a = res["anova"]
    return {a["source"][i]: {c: a[c][i] for c in a} for i in range(len(a["source"])) if a["analysis"][i] == analysis}


def check_against_statsmodels(res, factors, pool=()):
    cases = distinct_cases(res, factors)
    for analysis, column in (("sn", "sn_dB"), ("response", RESPONSE)):
        ours = snakesim_rows(res, analysis)
        theirs, ss_total = statsmodels_anova(cases, factors, column, pool)
        assert close(ours["total"]["ss"], ss_total)
        assert ours["total"]["df"] == len(cases) - 1
        for source, row in theirs.items():
            mine = ours[source]
            assert mine["df"] == int(row["df"]), (analysis, source)
            assert close(mine["ss"], row["sum_sq"], floor=1e-12 * ss_total), (analysis, source, mine["ss"], row["sum_sq"])
            if source == "error":
                continue
            assert mine["pooled"] == 0
            assert close(mine["f"], row["F"]), (analysis, source, mine["f"], row["F"])
            assert close(mine["p"], row["PR(>F)"]), (analysis, source, mine["p"], row["PR(>F)"])
        for source in pool:
            assert ours[source]["pooled"] == 1 and math.isnan(ours[source]["f"]) and math.isnan(ours[source]["p"])
    # one simulation per distinct parameter set
    assert res["status"]["cases"] == len(cases)
    assert len(res["runs"]["run"]) == len(cases)
    return snakesim_rows(res, "sn")


def test_readme_example_matches_statsmodels_on_the_smallest_array_and_on_l32(source_dir):
    scenario = source_dir / "experiments" / "paper002_coulomb.yaml"
    small = snakesim.taguchi(scenario, factors=README_FACTORS, response=RESPONSE, goal="smaller", set=SHORT, jobs=2)
    big = snakesim.taguchi(scenario, factors=README_FACTORS, response=RESPONSE, goal="smaller", set=SHORT, jobs=2,
                           array="L32")
    b = check_against_statsmodels(big, README_FACTORS)
    a = check_against_statsmodels(small, README_FACTORS)
    assert small["optimum"]["array"] == "L8(4^1 2^4)"
    assert (big["status"]["runs"], big["status"]["cases"]) == (32, 8)
    assert len(big["design"]["run"]) == 32
    # design.csv names the run whose case each run reuses: runs 1-4 of L32 are one parameter set
    d = big.to_pandas("design")
    for _, g in d.groupby(list(README_FACTORS)):
        assert g["case_run"].nunique() == 1 and g["case_run"].iloc[0] == g["run"].min()
    assert d["case_run"].tolist()[:4] == [1, 1, 1, 1]
    # 8 cases: 1 + 3 factor DF, 3 error DF (the K_n x alpha interaction), on either array
    assert (a["gait.K_n"]["df"], a["gait.alpha"]["df"], a["error"]["df"]) == (1, 3, 3)
    for source in ("gait.K_n", "gait.alpha", "error"):
        assert b[source]["df"] == a[source]["df"]
        assert close(b[source]["ss"], a[source]["ss"])
    # F and p are numbers: p < 0.05 is an array of bools
    assert small["anova"]["f"].dtype == np.float64 and small["anova"]["p"].dtype == np.float64
    significant = small["anova"]["p"] < 0.05
    assert significant.dtype == np.bool_


def test_paper002_l32_matches_statsmodels(source_dir):
    res = snakesim.taguchi(source_dir / "experiments" / "paper002_coulomb.yaml", factors=PAPER002_FACTORS,
                           response=RESPONSE, goal="smaller", set=SHORT, jobs=2, array="L32")
    sn = check_against_statsmodels(res, PAPER002_FACTORS)
    assert (res["status"]["runs"], res["status"]["cases"]) == (32, 32)
    # 6 unassigned 4-level columns (18 DF) and 3 DF that no column of L32(2^1 4^9) carries
    assert sn["error"]["df"] == 21


def test_pooling_matches_statsmodels_without_the_pooled_factor(source_dir):
    res = snakesim.taguchi(source_dir / "experiments" / "paper002_coulomb.yaml", factors=README_FACTORS,
                           response=RESPONSE, goal="smaller", set=SHORT, jobs=2, pool=["gait.alpha"])
    sn = check_against_statsmodels(res, README_FACTORS, pool=("gait.alpha",))
    assert sn["error"]["df"] == 6
    with pytest.raises(snakesim.InputError) as info:
        snakesim.taguchi(source_dir / "experiments" / "paper002_coulomb.yaml", factors=README_FACTORS,
                         response=RESPONSE, set=SHORT, pool=["gait.speed"])
    assert info.value.file == "--pool"


def test_saturated_design_has_ss_but_no_f_or_p(demo_path):
    # three 2-level factors on L4: 3 DF, all the factors'
    res = snakesim.taguchi(demo_path, factors={"gait.alpha": [0.3, 0.5], "gait.speed": [0.1, 0.2], "gait.K_n": [1, 2]},
                           response=RESPONSE, set={"run.duration": 0.2}, jobs=2)
    a = res["anova"]
    assert a["f"].dtype == np.float64 and a["p"].dtype == np.float64
    assert np.isnan(a["f"]).all() and np.isnan(a["p"]).all()
    factors = [i for i in range(len(a["source"])) if a["source"][i] not in ("error", "total")]
    assert all(a["df"][i] == 1 and a["ss"][i] > 0 for i in factors)
    assert "F and p are not available" in res["optimum"]["anova_error"]["sn"]
