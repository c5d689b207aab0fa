"""Properties over generated inputs (hypothesis): exact identities of the models, and bad input refused by name.

- the closed-form IK inverts the constant-curvature arc model exactly (its own premise);
- mirror symmetry: exchanging the panels mirrors the pose about z = -L_d/2;
- scale invariance: the forward model in units of L_d does not depend on L_d;
- every public function either returns finite numbers or raises ValueError / TypeError, over generated bad input
  (a solver's result may carry nan for a pose it reports as failed, with ``success`` False);
- read_table reads a cell only if it is a plain ASCII number (as float reads it) and names every other cell, and
  refuses bad arguments by name before it reads anything.
"""

import math
import re
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import flexpanel
from flexpanel import backbone_arc, constant_curvature_pose, forward_kinematics, inverse_kinematics
from flexpanel.backbone import arc, ik, k as kfit, printed as arc_printed
from flexpanel.paper_fk import model as paper_model
from flexpanel.paper_fk import printed as paper_printed
from flexpanel.prbm import mobility as prbm

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
lengths = st.floats(20.0, 800.0)
separations = st.floats(20.0, 500.0)


@SETTINGS
@given(L_a=lengths, L_b=lengths, L_d=separations)
def test_the_closed_form_inverts_the_constant_curvature_model(L_a, L_b, L_d):
    assume(abs(L_a - L_b) / L_d < 3.0)  # the arc turns by less than pi (x_M > 0)
    x_M, z_M, beta = constant_curvature_pose(L_a, L_b, L_d=L_d)
    assume(abs(z_M + L_d / 2) <= x_M)  # within Eq 15's range: |theta| <= pi/2
    ik_a, ik_b = inverse_kinematics(x_M, z_M, beta, k=L_d, L_d=L_d)  # k = L_d: the model's own k
    assert ik_a == pytest.approx(L_a, rel=1e-9, abs=1e-9) and ik_b == pytest.approx(L_b, rel=1e-9, abs=1e-9)


@SETTINGS
@given(x_M=st.floats(1.0, 1e4), height=st.floats(-0.999, 0.999), L_d=separations, beta=st.floats(-1.0, 1.0),
       k=st.floats(1.0, 1e3))
def test_the_closed_form_is_mirror_symmetric(x_M, height, L_d, beta, k):
    # |z_M + L_d/2| < x_M: on the edge of Eq 15's range itself, the mirrored -L_d - z_M rounds to either side
    z_M = -L_d / 2 + height * x_M
    try:
        down = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    except ValueError:  # a panel length <= 0: refused the same way mirrored
        with pytest.raises(ValueError):
            inverse_kinematics(x_M, -L_d - z_M, -beta, k=k, L_d=L_d)
        return
    up = inverse_kinematics(x_M, -L_d - z_M, -beta, k=k, L_d=L_d)
    assert up[0] == pytest.approx(down[1], rel=1e-12) and up[1] == pytest.approx(down[0], rel=1e-12)
    assert backbone_arc(x_M, z_M, L_d).theta == pytest.approx(-backbone_arc(x_M, -L_d - z_M, L_d).theta, abs=1e-12)


@settings(max_examples=25, deadline=None)
@given(L_a=st.floats(150.0, 400.0), L_b=st.floats(150.0, 400.0), scale=st.floats(0.01, 100.0))
def test_the_forward_model_is_mirror_symmetric_and_scale_invariant(L_a, L_b, scale):
    L_d = 210.0
    base = forward_kinematics(L_a, L_b, L_d=L_d)
    mirrored = forward_kinematics(L_b, L_a, L_d=L_d)
    scaled = forward_kinematics(L_a * scale, L_b * scale, L_d=L_d * scale)
    assert base.success and mirrored.success and scaled.success
    assert mirrored.x_M == pytest.approx(base.x_M, abs=1e-9) and mirrored.beta == pytest.approx(-base.beta, abs=1e-12)
    assert mirrored.z_M == pytest.approx(-L_d - base.z_M, abs=1e-9)
    np.testing.assert_allclose([scaled.x_M / scale, scaled.z_M / scale], [base.x_M, base.z_M], rtol=1e-9, atol=1e-9)
    assert scaled.beta == pytest.approx(base.beta, abs=1e-11)


# ---------------------------------------------------------------------------------------------------------------
# Bad input: every public function returns finite numbers or raises ValueError / TypeError.

BAD = st.one_of(
    st.sampled_from([None, True, False, "200", b"200", 1 + 2j, np.complex128(1.0), [1.0, "a"], [[1.0], [1.0, 2.0]],
                     np.ma.masked_array([200.0, 210.0], [0, 1]), np.array(["a"]), np.array([True]), object()]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, -1.0, 5e-324, 1e-310, 1e-300, 1e300, 1.7e308, -1e308]),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=3),
    st.integers(-10**400, 10**400),
)

def forward_with_geometry(L_a, L_b, L_d, **values):
    """The forward model with a Geometry of generated values (they reach the model's own scale checks)."""
    return forward_kinematics(L_a, L_b, L_d=L_d, geometry=flexpanel.Geometry(**values))


def ik_with_geometry(x_M, z_M, beta, L_d, **values):
    """The numerical IK with a Geometry of generated values."""
    return flexpanel.inverse_kinematics_numerical(x_M, z_M, beta, L_d=L_d, geometry=flexpanel.Geometry(**values))


# (callable, good arguments, the names that take generated values)
API = {
    "backbone_arc": (arc.backbone_arc, dict(x_M=200.0, z_M=-150.0, L_d=210.0)),
    "arc_length": (arc.backbone_length_eq18, dict(x_M=200.0, z_M=-150.0, L_d=210.0)),
    "arc_pose": (arc.arc_pose, dict(L_m=250.0, theta=0.3, L_d=210.0)),
    "constant_curvature_pose": (arc.constant_curvature_pose, dict(L_a=300.0, L_b=200.0, L_d=210.0)),
    "platform_points": (arc.platform_points, dict(x_M=200.0, z_M=-150.0, beta=0.3, L_d=210.0)),
    "inverse_kinematics": (ik.inverse_kinematics, dict(x_M=200.0, z_M=-150.0, beta=0.3, k=210.0, L_d=210.0)),
    "ik_percent_errors": (ik.ik_percent_errors, dict(x_M=200.0, z_M=-150.0, beta=0.3, L_a=250.0, L_b=190.0,
                                                     k=210.0, L_d=210.0)),
    "ik_error_parts": (ik.ik_error_parts, dict(x_M=200.0, z_M=-150.0, beta=0.3, L_a=250.0, L_b=190.0, k=210.0,
                                               L_d=210.0)),
    "fit_k": (kfit.fit_k, dict(delta_L=[50.0, 100.0], beta=[0.24, 0.48])),
    "k_standard_error": (kfit.k_standard_error, dict(delta_L=[50.0, 100.0, 150.0], beta=[0.24, 0.48, 0.71])),
    "k_mean_ratio": (kfit.k_mean_ratio, dict(delta_L=[50.0, 100.0], beta=[0.24, 0.48])),
    "fit_k_with_intercept": (kfit.fit_k_with_intercept, dict(delta_L=[50.0, 100.0, 150.0], beta=[0.24, 0.48, 0.71])),
    "fit_k_reversed": (kfit.fit_k_reversed, dict(delta_L=[50.0, 100.0], beta=[0.24, 0.48])),
    "eq12": (arc_printed.centre_offset_eq12, dict(x_M=200.0, z_M=-150.0, L_d=210.0)),
    "eq18_printed": (arc_printed.backbone_length_eq18_printed, dict(x_M=200.0, z_M=-150.0, L_d=210.0)),
    "mobility": (prbm.mobility, dict(n_links=5, n_lower_pairs=6, n_higher_pairs=0)),
    "panel1_length": (paper_model.panel1_length, dict(f=2e-5, lam=1.3, theta=0.9)),
    "panel2_x": (paper_model.panel2_x, dict(f=2e-5, lam=-0.5, theta=0.9)),
    "end_points": (paper_model.end_points, dict(f=1e-5, theta_1=0.2, theta_2=0.2, lambda_1=1.08, lambda_2=-0.94,
                                                L_d=210.0, side=-1)),
    "eq3_printed": (paper_printed.eq3_printed_length, dict(f=2e-5, lam=-0.5, theta=0.5)),
    "eq8_printed": (paper_printed.eq8_printed_z, dict(f=2e-5, lam=-0.5, theta=0.5, L_d=210.0)),
    "Geometry": (flexpanel.Geometry, dict(platform_width=205.0, base_clamp=5.0, platform_clamp=2.0,
                                          stiffness_ratio=1.1)),
    "forward_kinematics": (flexpanel.forward_kinematics, dict(L_a=300.0, L_b=200.0, L_d=210.0,
                                                              geometry=flexpanel.Geometry(205.0, 5.0, 2.0, 1.1))),
    "forward_kinematics with its geometry's values": (
        forward_with_geometry, dict(L_a=300.0, L_b=200.0, L_d=210.0, platform_width=205.0, base_clamp=5.0,
                                    platform_clamp=2.0, stiffness_ratio=1.1)),
    "inverse_kinematics_numerical": (flexpanel.inverse_kinematics_numerical,
                                     dict(x_M=240.0, z_M=-160.0, beta=0.45, L_d=210.0,
                                          geometry=flexpanel.Geometry(base_clamp=5.0))),
    "inverse_kinematics_numerical with its geometry's values": (
        ik_with_geometry, dict(x_M=240.0, z_M=-160.0, beta=0.45, L_d=210.0, base_clamp=5.0)),
    "paper_forward_kinematics": (flexpanel.paper_forward_kinematics, dict(L_a=300.0, L_b=200.0, L_d=210.0)),
}
#: Results whose radius and centre are infinite at the straight pose (curvature 0), as their docstrings say.
STRAIGHT_INFINITE = {"backbone_arc"}
#: Solvers report a pose they could not find with ``success`` False (and nan in its place), not by raising.
SOLVERS = {"forward_kinematics", "forward_kinematics with its geometry's values", "inverse_kinematics_numerical",
           "inverse_kinematics_numerical with its geometry's values", "paper_forward_kinematics"}
CASES = [(name, argument) for name, (_, good) in API.items() for argument in good if argument != "side"]


def finite(value):
    """Every number in a result (tuples, dataclasses and arrays included) is finite."""
    if isinstance(value, (tuple, list)):
        return all(finite(v) for v in value)
    if hasattr(value, "__dataclass_fields__"):
        return all(finite(getattr(value, name)) for name in value.__dataclass_fields__)
    if isinstance(value, int):  # an integer count (Eq 11) is exact however large
        return True
    if value is None:  # an unset option (a Geometry's platform_width: L_d), not a number
        return True
    return bool(np.all(np.isfinite(np.asarray(value, dtype=float))))


@pytest.mark.parametrize("name, argument", CASES)
@settings(max_examples=40, deadline=None)
@given(value=BAD)
def test_bad_input_is_refused_or_the_result_is_finite(name, argument, value):
    function, good = API[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a numpy warning is a silent nan, inf or 0 in the making
        try:
            result = function(**{**good, argument: value})
        except (ValueError, TypeError) as error:
            assert str(error)  # a message, naming the input (checked by each room's tests)
            return
    if name in SOLVERS:
        success = np.asarray(result.success)
        poses = [np.asarray(getattr(result, key)) for key in ("x_M", "z_M", "beta")]
        if success.any():
            assert all(finite(pose[success] if pose.shape == success.shape else pose) for pose in poses)
        return
    if name in STRAIGHT_INFINITE:  # r = inf and z_o = -inf at the exactly straight arc, as documented
        bent = np.asarray(result.curvature) != 0
        result = [np.asarray(getattr(result, field))[bent] if field in ("r", "z_o") else getattr(result, field)
                  for field in result.__dataclass_fields__]
    assert finite(result), f"{name}({argument}={value!r}) returned a non-finite result: {result!r}"


# ---------------------------------------------------------------------------------------------------------------
# read_table: a malformed number is refused with the file, line, column and cell named, or read as float reads it;
# bad arguments are refused by name before the file is looked at.

TABLE = "series,L_a,beta_deg\n1,200,13.38\n2,250,27.55\n{cell},300,40.72\n"
number_parts = st.tuples(
    st.sampled_from(["", " ", "\t", "\u00a0", "\u3000"]),                    # white space before
    st.sampled_from(["", "+", "-", "--", "+-"]),                               # signs
    st.text("0123456789_\u0661\u0663\uff11\uff19\u0967", min_size=0, max_size=6),  # digits, separators, other digits
    st.sampled_from(["", ".", ".."]),
    st.text("0123456789_\u0664", max_size=4),
    st.sampled_from(["", "e", "E", "e-", "E+", "e+-", "e_"]),                  # exponents
    st.text("0123456789\u0665", max_size=4),
    st.sampled_from(["", " ", "\t", "\u2003"]),                                # white space after
)


@settings(max_examples=300, deadline=None)
@given(parts=number_parts, integer=st.booleans())
def test_a_malformed_number_is_refused_by_name_or_read_as_float_reads_it(tmp_path_factory, parts, integer):
    cell = "".join(parts)
    path = tmp_path_factory.mktemp("cells") / "poses.csv"
    path.write_text(TABLE.format(cell=cell), encoding="utf-8")
    text = cell.strip()
    plain = re.fullmatch(r"[+-]?[0-9]+" if integer else r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?",
                         text)
    try:
        table = flexpanel.read_table(path, ["series", "L_a", "beta_deg"], integer=("series",) if integer else ())
    except ValueError as error:
        underflow = plain and float(text) == 0.0 and re.search("[1-9]", text.lower().split("e")[0])
        assert not plain or not math.isfinite(float(text)) or underflow  # only a real defect is refused
        assert str(error).startswith(f"{path}: row 3 (line 4), column 'series': {text!r} "), str(error)
        return
    read = table.series.iloc[2]
    assert plain, f"{cell!r} was read as {read!r}"
    assert read == float(text) and math.copysign(1, read) == math.copysign(1, float(text))


NAME_ARGUMENTS = st.one_of(
    st.sampled_from([None, "", b"L_a", 3, 1.5, True, object(), ["L_a", "L_a"], ["L_a", 3], ["L_a", None], {"L_a"},
                     {"L_a": 1}, ("L_a", b"L_b"), ["zz"], "zz", "L_a", ["L_a"], (), "x" * 300, ["x" * 300],
                     np.array(["L_a", "L_b"]), np.array([1, 2])]),
    st.lists(st.sampled_from(["L_a", "L_b", "beta_deg", "zz", ""]), max_size=4),
)
PATHS = st.sampled_from([b"data/table1.csv", 3, 1.5, None, "", object(), ["data/table1.csv"], True])


def valid_names(argument, value, columns):
    """The names read_table takes from ``value`` for ``argument``, or None where it must refuse them."""
    found = (value,) if isinstance(value, str) else value
    if found is None or isinstance(found, (bytes, dict, set)) or not hasattr(found, "__iter__"):
        return None
    found = tuple(found)
    if not all(isinstance(name, str) for name in found) or len(set(found)) < len(found):
        return None
    if argument == "columns":
        return found or None
    return found if set(found) <= set(columns) else None


@settings(max_examples=200, deadline=None)
@given(argument=st.sampled_from(["columns", "key", "positive", "integer"]), value=NAME_ARGUMENTS)
def test_read_table_refuses_bad_names_by_name_before_reading(tmp_path_factory, argument, value):
    folder = tmp_path_factory.mktemp("names")
    present = folder / "poses.csv"
    present.write_text(TABLE.format(cell="3"), encoding="utf-8")
    arguments = {"columns": ["series", "L_a", "beta_deg"], argument: value}
    names = valid_names(argument, value, arguments["columns"])
    with pytest.raises((TypeError, ValueError)) as info:  # a file that is not there: the arguments are refused first
        flexpanel.read_table(folder / "absent.csv", **arguments)
    assert str(info.value).startswith(f"{argument} ") if names is None else str(info.value).endswith("no such file")
    if names is None:
        with pytest.raises((TypeError, ValueError), match=rf"^{argument} "):
            flexpanel.read_table(present, **arguments)
    elif argument == "columns" and not set(names) <= {"series", "L_a", "beta_deg"}:
        with pytest.raises(ValueError, match=r"missing column\(s\)"):
            flexpanel.read_table(present, **arguments)
    elif argument == "integer" and "beta_deg" in names:
        with pytest.raises(ValueError, match=r"column 'beta_deg': '13.38' is not an integer"):
            flexpanel.read_table(present, **arguments)
    else:
        table = flexpanel.read_table(present, **arguments)
        assert list(table.columns) == list(names if argument == "columns" else arguments["columns"])
        assert len(table) == 3


@settings(max_examples=50, deadline=None)
@given(path=PATHS)
def test_read_table_refuses_a_path_that_is_not_a_path_by_name(path):
    with pytest.raises((TypeError, ValueError), match=r"^path must"):
        flexpanel.read_table(path, ["L_a"])
