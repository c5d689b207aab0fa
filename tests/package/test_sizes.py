"""Small files and short functions: no module over 900 lines, no function body over 120 lines, in all of src/.

A function's body is counted from its first statement after the docstring to its last line.
Offenders are listed by name; those known and left for later work are in ALLOWED below, each
with its size then, so that the list can only shrink.
"""

import ast
from pathlib import Path

import flexpanel

PACKAGE = Path(flexpanel.__file__).parent
MODULE_LINES = 900
FUNCTION_LINES = 120

#: Known offenders outside the rooms restructured so far (to be split; remove a line when its file is).
ALLOWED = {}


def body_lines(function):
    """Lines of a function's body without its docstring (0 for a docstring alone)."""
    body = function.body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
            and isinstance(body[0].value.value, str):
        body = body[1:]
    return body[-1].end_lineno - body[0].lineno + 1 if body else 0


def sizes():
    """(module lines by file, function body lines by 'file:function') for every module of the package."""
    modules, functions = {}, {}
    for path in sorted(PACKAGE.rglob("*.py")):
        name = path.relative_to(PACKAGE).as_posix()
        text = path.read_text()
        modules[name] = len(text.splitlines())
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                functions[f"{name}:{node.name}"] = body_lines(node)
    return modules, functions


def test_no_module_is_over_900_lines():
    modules, _ = sizes()
    offenders = {name: lines for name, lines in modules.items() if lines > MODULE_LINES}
    known = {name: lines for name, lines in offenders.items() if name in ALLOWED and lines <= ALLOWED[name]}
    assert offenders == known, f"modules over {MODULE_LINES} lines: {offenders}"


def test_no_function_body_is_over_120_lines():
    _, functions = sizes()
    assert {name: lines for name, lines in functions.items() if lines > FUNCTION_LINES} == {}


def test_the_allowed_offenders_still_offend():
    modules, _ = sizes()
    assert all(modules.get(name, 0) > MODULE_LINES for name in ALLOWED), "an allowed module is now small: remove it"


def test_body_lines_counts_without_the_docstring():
    tree = ast.parse('def f():\n    """Doc\n    string."""\n    a = 1\n    return a\n')
    assert body_lines(tree.body[0]) == 2
