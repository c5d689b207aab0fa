"""The small text-and-number files (claim criteria, parameters, recorded timings): numbers read by read_table's rule."""

import csv

import pytest

import flexpanel.data.paper as paper
import flexpanel.data.recorded as recorded
from flexpanel.data import BENCHMARKS_DIR
from flexpanel.data.tables import read_text_table

#: Cells Python's float reads and the rule refuses: a digit separator, Arabic-Indic and full-width digits.
NOT_ASCII_NUMBERS = ["1_200", "\u0661\u0662", "\uff11\uff12", "0.\u0669"]


@pytest.mark.parametrize("text", NOT_ASCII_NUMBERS + ["nan", "inf", "high"])
def test_a_cell_that_is_not_an_ascii_number_is_named_with_its_file_line_and_column(tmp_path, text):
    path = tmp_path / "t.csv"
    path.write_text(f"id,value,note\n\na,1.5,\"x, y\"\nb,{text},z\n", encoding="utf-8")
    with pytest.raises(ValueError, match=rf"t.csv: row 2, line 4, column value: '{text}' is not "):
        read_text_table(path, numeric=["value"])
    with pytest.raises(ValueError, match=rf"t.csv: item 'b', column value: '{text}' is not .* \(row 2, line 4\)"):
        read_text_table(path, numeric=["value"], key="id", row_name="item")


def test_numbers_text_and_empty_cells(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("id,value,count,note\na, 2.5e-3 ,3,\"x, y\"\nb,,,\n", encoding="utf-8")
    table = read_text_table(path, columns=["note"], numeric=["value"], integer=["count"])
    assert table["value"].tolist()[0] == 0.0025 and table["count"].tolist()[0] == 3.0
    assert table[["value", "count"]].iloc[1].isna().all() and table["note"].tolist() == ["x, y", ""]
    with pytest.raises(ValueError, match=r"column count: '3.0' is not an integer"):
        path.write_text("id,count\na,3.0\n", encoding="utf-8")
        read_text_table(path, integer=["count"])
    with pytest.raises(ValueError, match=r"missing column\(s\) \['unit'\]"):
        read_text_table(path, columns=["unit"])


@pytest.mark.parametrize("text", NOT_ASCII_NUMBERS)
def test_claim_criteria_read_thresholds_by_the_rule(tmp_path, monkeypatch, text):
    (tmp_path / "claim_criteria.csv").write_text(f"id,short,criterion,threshold,unit\nk_linear,k,R2,{text},\n",
                                                 encoding="utf-8")
    monkeypatch.setattr(paper, "DATA_DIR", tmp_path)
    with pytest.raises(ValueError, match=rf"claim_criteria.csv: claim 'k_linear', column threshold: '{text}' is not"):
        paper.claim_criteria()


@pytest.mark.parametrize("text", NOT_ASCII_NUMBERS)
def test_paper_parameters_are_read_by_the_rule(tmp_path, monkeypatch, text):
    (tmp_path / "parameters.csv").write_text(f"name,value,unit,source\nL_x,{text},m,\nn_x,{text},count,\n",
                                             encoding="utf-8")
    monkeypatch.setattr(paper, "DATA_DIR", tmp_path)
    paper.paper_parameter.cache_clear()
    try:
        with pytest.raises(ValueError, match=rf"parameters.csv: parameter 'L_x', column 'value': '{text}' is not"):
            paper.paper_parameter("L_x")
        with pytest.raises(ValueError, match=rf"parameters.csv: parameter 'n_x', column 'value': '{text}' is not"):
            paper.paper_count("n_x")
    finally:
        paper.paper_parameter.cache_clear()


@pytest.mark.parametrize("text", NOT_ASCII_NUMBERS)
def test_recorded_timings_are_read_by_the_rule(tmp_path, text):
    with open(BENCHMARKS_DIR / "results_ik.csv", newline="", encoding="utf-8") as file:
        header, first = list(csv.reader(file))[:2]
    first[header.index("wall")] = text  # the first row's wall time written otherwise
    path = tmp_path / "results.csv"
    with open(path, "w", newline="", encoding="utf-8") as file:
        csv.writer(file).writerows([header, first])
    with pytest.raises(ValueError, match=rf"results.csv: quantity '{first[0]}', column wall: '{text}' is not .*"
                                         r"\(row 1, line 2\)"):
        recorded.read_recorded(path)


def test_recorded_targets_and_budgets_read_as_before():
    assert recorded.read_recorded()["wall"].dtype == float
    assert recorded.real_time_budgets() == {"1 kHz control loop": 0.001, "100 Hz control loop": 0.01}
    assert recorded.benchmark_targets().loc["numerical_warm", "forward_solves"] == 1.5
