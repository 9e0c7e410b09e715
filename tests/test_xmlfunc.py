"""Tests of icerisk.xmlfunc: tables and operators by hand, and equality with JSBSim.

The JSBSim cross-check loads the stub airframe ``tests/jsbsim/aircraft/xmlfunc_stub`` through
``icerisk.fdm.session.FDMSession`` in a child process (one FGFDMExec per process) and compares every
function value on a grid of inputs.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from icerisk import xmlfunc
from icerisk.xmlfunc import XmlSubsetError, canonical_name, parse_function, parse_xml

STUB_ROOT = Path(__file__).parent / "jsbsim"
STUB_FILE = STUB_ROOT / "aircraft" / "xmlfunc_stub" / "xmlfunc_stub.xml"

# Interpolation is a handful of floating-point operations on O(1) numbers: the hand values below
# are exact decimal fractions, so agreement to 1e-12 (a few hundred ulp) is round-off only.
ROUND_OFF = 1e-12


def compile_text(text: str) -> xmlfunc.XmlFunction:
    return parse_function(parse_xml(text, source="inline.xml"))


def assert_close(actual, expected, rtol=ROUND_OFF, atol=ROUND_OFF):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    with np.errstate(invalid="ignore"):  # inf - inf in the error report of the inf cases
        error = np.max(np.abs(actual - expected) / np.maximum(np.abs(expected), 1.0), initial=0.0)
    assert np.allclose(actual, expected, rtol=rtol, atol=atol), f"max rel. error {error:.3e}"


TABLE_1D = """<function name="t1"><table>
  <independentVar>x</independentVar>
  <tableData>
    -2.0  1.0
     0.0  3.0
     1.5 -0.5
  </tableData></table></function>"""


def test_table_1d_interpolates_and_clamps():
    f = compile_text(TABLE_1D)
    x = np.array([-5.0, -2.0, -1.0, -0.5, 0.0, 0.75, 1.5, 9.0])
    # by hand: clamp to 1.0 below -2, slope 1 on [-2, 0], slope -3.5/1.5 on [0, 1.5], clamp -0.5
    expected = [1.0, 1.0, 2.0, 2.5, 3.0, 3.0 - 0.75 * 3.5 / 1.5, -0.5, -0.5]
    assert_close(f({"x": x}), expected)
    assert f.required_properties == {"x"}


TABLE_2D = """<function><table>
  <independentVar lookup="row">r</independentVar>
  <independentVar lookup="column">c</independentVar>
  <tableData>
          0.0   10.0
    0.0   1.0    2.0
    1.0   3.0    6.0
  </tableData></table></function>"""


@pytest.mark.parametrize(
    ("row", "column", "expected"),
    [
        (0.5, 5.0, (1.0 + 2.0 + 3.0 + 6.0) / 4.0),  # centre: mean of the four corners
        (0.25, 0.0, 1.0 + 0.25 * 2.0),  # along the first column
        (1.0, 2.5, 3.0 + 0.25 * 3.0),  # along the last row
        (-3.0, -4.0, 1.0),  # clamped on both axes, lower corner
        (7.0, 99.0, 6.0),  # clamped on both axes, upper corner
        (0.5, 20.0, 4.0),  # clamped column, interpolated row: (2 + 6) / 2
    ],
)
def test_table_2d_bilinear_and_clamped(row, column, expected):
    assert_close(compile_text(TABLE_2D)({"r": row, "c": column}), expected)


TABLE_3D = """<table>
  <independentVar lookup="row">r</independentVar>
  <independentVar lookup="column">c</independentVar>
  <independentVar lookup="table">k</independentVar>
  <tableData breakPoint="0">
         0  1
     0   0  1
     1   2  3
  </tableData>
  <tableData breakPoint="2">
         0  1
     0  10 11
     1  12 13
  </tableData></table>"""


@pytest.mark.parametrize(
    ("k", "expected"),
    [(-1.0, 1.5), (0.0, 1.5), (0.5, 1.5 + 0.25 * 10.0), (2.0, 11.5), (5.0, 11.5)],
)
def test_table_3d_interpolates_between_breakpoints(k, expected):
    # at the centre (r, c) = (0.5, 0.5) each sub-table gives the mean of its corners
    assert_close(compile_text(TABLE_3D)({"r": 0.5, "c": 0.5, "k": k}), expected)


def test_table_3d_batched_matches_scalar_calls():
    f = compile_text(TABLE_3D)
    rng = np.random.default_rng(np.random.SeedSequence(7))
    r, c, k = rng.uniform(-0.5, 1.5, (3, 50))
    batched = f({"r": r, "c": c, "k": k * 2.0})
    single = [f({"r": a, "c": b, "k": 2.0 * d}) for a, b, d in zip(r, c, k, strict=True)]
    assert batched.shape == (50,)
    assert_close(batched, single, rtol=0.0, atol=0.0)


OPERATOR_CASES = [
    ("<product><v>2</v><v>3</v><p>x</p></product>", 6.0 * 1.5),
    ("<sum><v>2</v><v>3</v><p>x</p></sum>", 6.5),
    ("<difference><v>2</v><v>3</v><p>x</p></difference>", -2.5),
    ("<quotient><v>3</v><p>x</p></quotient>", 2.0),
    ("<quotient><v>3</v><v>0</v></quotient>", math.inf),  # JSBSim returns HUGE_VAL
    ("<pow><p>x</p><v>2</v></pow>", 2.25),
    ("<abs><p>-x</p></abs>", 1.5),
    ("<sqrt><v>6.25</v></sqrt>", 2.5),
    ("<sin><v>0.5</v></sin>", math.sin(0.5)),
    ("<cos><v>0.5</v></cos>", math.cos(0.5)),
    ("<tan><v>0.5</v></tan>", math.tan(0.5)),
    ("<atan><v>0.5</v></atan>", math.atan(0.5)),
    ("<toradians><v>90</v></toradians>", math.pi / 2.0),
    ("<todegrees><v>3.141592653589793</v></todegrees>", 180.0),
    ("<min><v>2</v><p>x</p><v>4</v></min>", 1.5),
    ("<max><v>2</v><p>x</p><v>4</v></max>", 4.0),
    ("<lt><p>x</p><v>1.5</v></lt>", 0.0),
    ("<le><p>x</p><v>1.5</v></le>", 1.0),
    ("<gt><p>x</p><v>1</v></gt>", 1.0),
    ("<ge><p>x</p><v>2</v></ge>", 0.0),
    ("<eq><p>x</p><v>1.5</v></eq>", 1.0),
    ("<nq><p>x</p><v>1.5</v></nq>", 0.0),
    ("<sqrt><v>-1</v></sqrt>", -math.inf),  # JSBSim returns -HUGE_VAL
    ("<and><v>1</v><v>-1</v><v>0.5</v></and>", 1.0),  # |x| in [1e-9, 1 + 1e-9] is true
    ("<and><v>1</v><v>0</v></and>", 0.0),
    ("<or><v>0</v><v>1</v></or>", 1.0),
    ("<or><v>0</v><v>1e-10</v></or>", 0.0),  # |x| < 1e-9 is false
    ("<not><v>1</v></not>", 0.0),
    ("<not><v>0</v></not>", 1.0),
    ("<ifthen><gt><p>x</p><v>1</v></gt><v>7</v><v>8</v></ifthen>", 7.0),
    ("<ifthen><v>0</v><v>7</v><v>8</v></ifthen>", 8.0),
    ("<property>-x</property>", -1.5),
    ("<value>-2.5e1</value>", -25.0),
]


@pytest.mark.parametrize(("text", "expected"), OPERATOR_CASES)
def test_operator(text, expected):
    assert_close(compile_text(f"<function>{text}</function>")({"x": 1.5}), expected)


def test_every_operator_is_tested():
    tested = {text[1 : text.index(">")] for text, _ in OPERATOR_CASES}
    assert {*xmlfunc.OPERATORS, *xmlfunc.LOGIC_OPERATORS} <= tested


@pytest.mark.parametrize("operator", ["and", "or", "not", "ifthen"])
def test_logical_operand_outside_zero_one_is_an_error_like_jsbsim(operator):
    arguments = {"and": 2, "or": 2, "not": 1, "ifthen": 3}[operator]
    text = f"<function>\n<{operator}>" + "<p>x</p>" * arguments + f"</{operator}></function>"
    with pytest.raises(xmlfunc.XmlEvaluationError, match=f"line 2, <{operator}>.*not 0 or 1"):
        compile_text(text)({"x": np.array([0.0, 1.0, 1.5])})


def test_ifthen_selects_per_batch_element():
    f = compile_text("<function><ifthen><p>c</p><p>a</p><p>-a</p></ifthen></function>")
    result = f({"c": np.array([1.0, 0.0, -1.0]), "a": np.array([1.0, 2.0, 3.0])})
    assert_close(result, [1.0, -2.0, 3.0], rtol=0.0, atol=0.0)


def test_indexed_names_are_canonical():
    assert canonical_name("propulsion/engine[0]/thrust-lbs") == "propulsion/engine/thrust-lbs"
    f = compile_text("<function><p>fcs/throttle-cmd-norm[0]</p></function>")
    assert f.required_properties == {"fcs/throttle-cmd-norm"}
    assert f({"fcs/throttle-cmd-norm[0]": 0.4}) == 0.4


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("<function>\n<product><v>1</v><ln><v>2</v></ln></product></function>", "line 2, <ln>"),
        ("<function><quotient><v>1</v></quotient></function>", "needs 2 arguments, got 1"),
        ("<function><v>1</v><v>2</v></function>", "exactly one expression"),
        ("<function><v>abc</v></function>", "expected a number"),
        (
            "<function><table><independentVar>x</independentVar>"
            "<tableData>0 1\n0 2</tableData></table></function>",
            "strictly increasing",
        ),
        (
            "<function><table><independentVar lookup='col'>x</independentVar>"
            "<tableData>0 1</tableData></table></function>",
            "lookup='col'",
        ),
        (
            "<function><table><independentVar>x</independentVar>"
            "<independentVar lookup='column'>y</independentVar>"
            "<tableData>0 1\n0 2</tableData></table></function>",
            "2-D <tableData>",
        ),
        ("<function><and><v>1</v></and></function>", "needs 2..n arguments, got 1"),
    ],
)
def test_bad_input_names_file_line_and_element(text, fragment):
    with pytest.raises(XmlSubsetError) as error:
        compile_text(text)
    assert "inline.xml, line" in str(error.value)
    assert fragment in str(error.value)


def test_missing_property_is_named():
    with pytest.raises(KeyError, match="property 'y' has no value"):
        compile_text("<function><p>y</p></function>")({"x": 1.0})


FUNCTION_SET = """<aerodynamics>
  <function name="late"><product><p>early</p><v>2</v></product></function>
  <function name="early"><sum><p>x</p><v>1</v></sum></function>
  <axis name="LIFT">
    <function name="lift-1"><p>late</p></function>
    <function><p>x</p></function>
  </axis>
  <axis name="PITCH"><function name="pitch-1"><v>-1</v></function></axis>
</aerodynamics>"""


def test_function_set_orders_dependencies_and_sums_axes():
    functions = xmlfunc.collect_functions(parse_xml(FUNCTION_SET, "set.xml"))
    order = functions.evaluation_order()
    assert order.index("early") < order.index("late") < order.index("lift-1")
    assert functions.inputs == {"x"}
    values = functions.evaluate({"x": np.array([0.0, 1.0])})
    # LIFT = late + x = 2 (x + 1) + x
    assert_close(functions.axis_sum("LIFT", values), [2.0, 5.0], rtol=0.0, atol=0.0)
    assert functions.axes["PITCH"] == ("pitch-1",)
    assert functions.axes["LIFT"] == ("lift-1", "aero/axis/LIFT/1")


def test_function_set_rejects_cycles_and_duplicates():
    cyclic = "<a><function name='u'><p>w</p></function><function name='w'><p>u</p></function></a>"
    with pytest.raises(XmlSubsetError, match="cyclic functions"):
        xmlfunc.collect_functions(parse_xml(cyclic)).evaluation_order()
    twice = "<a><function name='u'><v>1</v></function><function name='u'><v>2</v></function></a>"
    with pytest.raises(XmlSubsetError, match="already defined"):
        xmlfunc.collect_functions(parse_xml(twice))


# --------------------------------------------------------------------------------------------
# Equality with JSBSim
# --------------------------------------------------------------------------------------------

PROBE = """
import json, sys
from pathlib import Path
from icerisk.fdm.session import FDMSession
root, model, names = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
points = json.loads(sys.stdin.read())
session = FDMSession(root=Path(root), aircraft=model)
missing = [name for name in names if not session.has_property(name)]
values = []
for point in points:
    session.set_properties(point)
    values.append([session.get(name) for name in names])
print(json.dumps({"missing": missing, "values": values}))
"""


def jsbsim_values(names: list[str], points: list[dict[str, float]]) -> np.ndarray:
    """Evaluate JSBSim properties at input points, in a child process (one FGFDMExec each)."""
    env = {**os.environ, "JSBSIM_DEBUG": "0"}
    completed = subprocess.run(
        [sys.executable, "-c", PROBE, str(STUB_ROOT), STUB_FILE.stem, json.dumps(names)],
        input=json.dumps(points),
        capture_output=True,
        text=True,
        env=env,
        check=True,
        timeout=120,
    )
    result = json.loads(completed.stdout.strip().splitlines()[-1])
    assert result["missing"] == [], f"JSBSim lacks {result['missing']}"
    return np.array(result["values"], dtype=float)


def test_functions_equal_jsbsim_on_a_grid():
    functions = xmlfunc.load_functions(STUB_FILE)
    names = list(functions.functions)
    assert functions.inputs == {"test/x", "test/y", "test/z"}
    rng = np.random.default_rng(np.random.SeedSequence(2026))
    # breakpoints, exact zeros (eq/nq and the zero-denominator quotient), beyond both ends
    special = np.array([-3.0, -2.0, -1.0, 0.0, 0.5, 1.5, 2.0, 4.0, 6.0])
    grid = np.array(np.meshgrid(special, special[::2], special[1::2])).reshape(3, -1)
    x, y, z = np.concatenate([grid, rng.uniform(-4.0, 5.0, (3, 200))], axis=1)
    points = [
        {"test/x": a, "test/y": b, "test/z": c}
        for a, b, c in zip(x.tolist(), y.tolist(), z.tolist(), strict=True)
    ]
    reference = jsbsim_values(names, points)
    values = functions.evaluate({"test/x": x, "test/y": y, "test/z": z})
    for column, name in enumerate(names):
        ours = np.broadcast_to(values[name], x.shape)
        theirs = reference[:, column]
        same_inf = np.isinf(theirs) & (ours == theirs)
        finite = ~same_inf
        # same formulas in double precision: differences are round-off of the interpolation
        # arithmetic (a few ulp of O(10) values) -> 1e-12 relative to max(|value|, 1)
        error = np.abs(ours[finite] - theirs[finite]) / np.maximum(np.abs(theirs[finite]), 1.0)
        assert np.all(np.isfinite(theirs) | same_inf), f"{name}: inf mismatch"
        assert error.max(initial=0.0) < ROUND_OFF, f"{name}: max rel. error {error.max():.3e}"
    assert functions.axes["LIFT"] == ("test/lift-a", "test/lift-b")


def test_frozen_sub_expressions_are_cached_per_frame_only():
    text = """<a>
      <function name="f"><product><p>x</p><sum><v>1</v><product><p>k</p><p>e</p></product></sum>
        </product></function>
      <function name="g"><sum><p>f</p><table><independentVar>k</independentVar>
        <tableData>0 0
                   1 10</tableData></table></sum></function></a>"""
    plain = xmlfunc.collect_functions(parse_xml(text))
    frozen = xmlfunc.collect_functions(parse_xml(text))
    frozen.freeze({"x"})
    first = {"x": np.array([1.0, 2.0]), "k": np.array([0.5, 0.2]), "e": np.array([0.1, 0.3])}
    moved = {**first, "x": np.array([3.0, -1.0])}  # a later stage: only x changes
    changed = {**moved, "k": np.array([0.9, 0.0])}  # a new frame: k changes too
    for props, same_frame in ((first, False), (moved, True), (changed, False)):
        ours = frozen.evaluate(props, same_frame=same_frame)
        reference = plain.evaluate(props)
        for name in ("f", "g"):
            # the cached parts are the same floating-point operations: exact equality
            assert np.array_equal(ours[name], reference[name]), (name, props)
    # misuse on purpose: a frame-constant input changed but same_frame=True keeps the cached
    # (1 + k e) of the last frame, which shows the cache is really used (any evaluation
    # without same_frame, of any function set, starts a new frame)
    frozen.evaluate(changed)
    stale = frozen.evaluate({**changed, "k": np.array([0.0, 0.0])}, same_frame=True)
    assert np.array_equal(stale["f"], changed["x"] * (1 + changed["k"] * changed["e"]))


def test_uniform_column_key_path_equals_the_general_path():
    """A batch with one column value (e.g. the flaps) takes a pre-sliced 1-D path."""
    f = compile_text(TABLE_2D)
    rows = np.array([-1.0, 0.0, 0.3, 0.77, 1.0, 2.0])
    uniform = f({"r": rows, "c": np.full(rows.size, 3.7)})
    mixed = f({"r": np.append(rows, 0.5), "c": np.append(np.full(rows.size, 3.7), 9.0)})
    # bilinear interpolation in another order of operations: round-off of O(1) values
    assert_close(uniform, mixed[:-1], rtol=1e-14, atol=1e-14)
    assert_close(mixed[-1], f({"r": 0.5, "c": 9.0}), rtol=1e-14, atol=1e-14)
