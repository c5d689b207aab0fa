"""One recipe per result table: RESULTS names each table's builder, and both the notebook that owns the table and
compute_results() call that builder, nothing else."""

import ast
import importlib
import inspect
import json
import re
from pathlib import Path

import pandas as pd
import pytest

from flexpanel.report import compute
from flexpanel.report.results import RESULTS, builder_function, result_tables

ROOT = Path(__file__).resolve().parents[2]
BUILDERS = sorted({spec.builder for spec in RESULTS.values()})
#: What compute_results may call besides the builders: the paper's data, and the tables taken from the builders'
#: return values.
INPUTS = {"load_table1", "load_tables2_6", "paper_parameter", "result_tables"}


@pytest.mark.parametrize("builder", BUILDERS)
def test_every_builder_string_names_a_function_its_module_exports(builder):
    function = builder_function(builder)
    module, _, name = builder.rpartition(".")
    assert callable(function) and function.__name__ == name
    assert name in importlib.import_module(module).__all__


def test_compute_results_calls_the_registered_builders_and_nothing_else():
    source = inspect.getsource(compute.compute_results)
    tree = ast.parse(source)
    registered = {builder_function(builder) for builder in BUILDERS}
    called = [node.func for node in ast.walk(tree) if isinstance(node, ast.Call)]
    assert all(isinstance(func, ast.Name) for func in called), "only plain function names are called"
    others = {func.id for func in called if getattr(compute, func.id) not in registered}
    assert others <= INPUTS, f"compute_results calls what builds no table: {sorted(others - INPUTS)}"
    # Every builder is called once, and its return value is what the table is taken from.
    returned, = [node for node in ast.walk(tree) if isinstance(node, ast.Dict)]
    keys = [key.id for key in returned.keys]
    assert {getattr(compute, key) for key in keys} == registered and len(keys) == len(registered)
    for key, value in zip(keys, returned.values):
        call = value.body if isinstance(value, ast.IfExp) else value  # a study given instead, for a test session
        assert isinstance(call, ast.Call) and call.func.id == key, key


def test_result_tables_takes_each_table_from_its_builder_and_refuses_anything_else():
    def table1_ratio_check():
        """Not the registered builder: a function of another module with the same name."""
    with pytest.raises(ValueError, match="build no result table"):
        result_tables({table1_ratio_check: pd.DataFrame()})
    with pytest.raises(ValueError, match="missing: .*table1_ratio_check"):
        result_tables({})


def notebook_code(stem):
    cells = json.loads((ROOT / "notebooks" / f"{stem}.ipynb").read_text())["cells"]
    return "\n".join("".join(cell["source"]) for cell in cells if cell["cell_type"] == "code")


@pytest.mark.parametrize("name", sorted(RESULTS))
def test_the_notebook_that_owns_a_table_calls_its_builder(name):
    spec = RESULTS[name]
    function = spec.builder.rpartition(".")[2]
    assert re.search(rf"\b{function}\(", notebook_code(spec.notebook)), f"{spec.notebook} does not call {function}"
