"""Reading and writing point files: round trips, syntax, and every error path."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mwt.atomic import atomic_path
from mwt.edgefile import read_edges
from mwt.instances import Instance, InstanceError, read_instance, uniform, write_instance
from mwt.instances.io import format_instance, read_raw

TRIANGLE = "0 0\n1 0\n0 1\n"


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("suffix", [".txt", ".csv", ".tsp", ".json"])
def test_round_trip_is_bit_exact(tmp_path, suffix):
    inst = uniform(60, 11)
    path = write_instance(inst, tmp_path / f"inst{suffix}")
    back = read_instance(path)
    assert back.sha256 == inst.sha256
    assert back.points.tobytes() == inst.points.tobytes()
    if suffix != ".csv":  # CSV carries coordinates only
        assert back.id == inst.id
    if suffix in (".txt", ".json"):
        assert back.metadata["seed"] == 11
        assert back.metadata["params"] == inst.metadata["params"]
    assert back.metadata["format"] in {"text", "csv", "tsplib", "json"}


def test_text_accepts_comments_commas_header_and_blank_lines(tmp_path):
    p = write(tmp_path, "a.txt", "# a comment\nx, y\n\n0,0  # origin\n1\t0\n  0 , 1\n2 2\n")
    inst = read_instance(p)
    assert inst.points.tolist() == [[0, 0], [1, 0], [0, 1], [2, 2]]
    assert inst.id == "a"


def test_csv_header_picks_the_x_and_y_columns(tmp_path):
    p = write(tmp_path, "a.csv", "label,y,x\np,0,0\nq,0,1\nr,1,0\n")
    assert read_instance(p).points.tolist() == [[0, 0], [1, 0], [0, 1]]


def test_tsplib_reads_the_shared_format(tmp_path):
    text = (
        "NAME : tiny\nTYPE : TSP\nCOMMENT : test\nDIMENSION: 4\nEDGE_WEIGHT_TYPE : EUC_2D\n"
        "NODE_COORD_SECTION\n 1 0 0\n 2 10 0\n 3 0 10\n 4 3.5 2e0\nEOF\n"
    )
    inst = read_instance(write(tmp_path, "t.tsp", text))
    assert inst.id == "tiny"
    assert inst.n == 4
    assert inst.metadata["tsplib"]["EDGE_WEIGHT_TYPE"] == "EUC_2D"


def test_dedupe_keeps_the_first_and_records_the_rest(tmp_path):
    p = write(tmp_path, "d.txt", "0 0\n1 0\n0 1\n1 0\n-0.0 0\n")
    with pytest.raises(
        InstanceError, match=r"d.txt:4: point \(1.0, 0.0\) duplicates the point at .*d.txt:2"
    ):
        read_instance(p)
    inst = read_instance(p, dedupe=True)
    assert inst.n == 3
    dropped = inst.metadata["dropped_duplicates"]
    assert [(d["at"], d["duplicate_of"]) for d in dropped] == [(4, 2), (5, 1)]


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("few.txt", "0 0\n1 1\n", r"few.txt: 2 point\(s\) found; a triangulation needs at least 3"),
        ("line.txt", "0 0\n1 1\n2 2\n5 5\n", "line.txt: all 4 points are collinear"),
        ("nan.txt", TRIANGLE + "nan 3\n", r"nan.txt:4: non-finite coordinate \(nan, 3.0\)"),
        ("inf.txt", "0 0\ninf 1\n0 1\n", r"inf.txt:2: non-finite coordinate"),
        ("big.txt", TRIANGLE + "1e200 0\n", r"big.txt:4: coordinate \(1e\+200, 0.0\) is out of "),
        ("huge.txt", TRIANGLE + "1e100 0\n", r"huge.txt:4: .*0 or 2\^-142 <= \|c\| <= 2\^201"),
        ("tiny.txt", TRIANGLE + "1e-170 0\n", r"tiny.txt:4: coordinate \(1e-170, 0.0\) is out of"),
        ("word.txt", TRIANGLE + "1 abc\n", r"word.txt:4: not a number: 'abc'"),
        ("three.txt", TRIANGLE + "1 2 3\n", r"three.txt:4: expected 2 coordinates 'x y', got 3"),
        ("late.txt", TRIANGLE + "x y\n", r"late.txt:4: not a number: 'x'"),
        ("empty.txt", "# nothing\n", r"empty.txt: 0 point\(s\) found"),
        ("meta.txt", "# metadata: {oops\n" + TRIANGLE, r"meta.txt:1: bad metadata JSON"),
        (
            "c.csv",
            "x,y\n0,0\n1,0\n0,1,5\n",
            r"c.csv:4: expected 2 columns like the header|c.csv:4: expected",
        ),
        ("bad.json", '{"points": [[0, 0], [1, 0]\n', r"bad.json:2: invalid JSON"),
        (
            "pt.json",
            '{"points": [[0, 0], [1, 0], [0, "a"]]}',
            r"pt.json:points\[2\]: expected \[x, y\]",
        ),
        ("nopts.json", '{"id": "x"}', r"nopts.json: expected an object"),
        (
            "nanj.json",
            '{"points": [[0, 0], [1, 0], [NaN, 1]]}',
            r"nanj.json:points\[2\]: non-finite",
        ),
    ],
)
def test_bad_input_names_file_and_line(tmp_path, name, text, message):
    with pytest.raises(InstanceError, match=message):
        read_instance(write(tmp_path, name, text))


TSP_HEAD = "NAME : t\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : {ewt}\nNODE_COORD_SECTION\n"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            TSP_HEAD.format(ewt="GEO") + "1 0 0\n2 1 0\n3 0 1\n",
            r"t.tsp:4: EDGE_WEIGHT_TYPE 'GEO' is not supported",
        ),
        (
            TSP_HEAD.format(ewt="EUC_2D") + "1 0 0\n2 1 0\n",
            r"t.tsp:7: truncated: DIMENSION = 3 \(line 3\) but only 2",
        ),
        (
            TSP_HEAD.format(ewt="EUC_2D") + "1 0 0\n2 1 0\n3 0 1\n4 1 1\n",
            r"t.tsp:9: more coordinate lines than DIMENSION = 3",
        ),
        (
            TSP_HEAD.format(ewt="EUC_2D") + "1 0 0\n1 1 0\n3 0 1\n",
            r"t.tsp:7: node index 1 repeats the one at line 6",
        ),
        (TSP_HEAD.format(ewt="EUC_2D") + "1 0 0\n2 1\n", r"t.tsp:7: expected 'index x y'"),
        (TSP_HEAD.format(ewt="EUC_2D") + "1 0 0\n2 1 zz\n3 0 1\n", r"t.tsp:7: not a number: 'zz'"),
        (
            "NAME : t\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n",
            r"t.tsp:3: no NODE_COORD_SECTION found",
        ),
        (
            "NAME : t\nDIMENSION : x\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n",
            r"t.tsp:2: DIMENSION 'x' is not an integer",
        ),
        (
            "NAME : t\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n",
            r"t.tsp:3: DIMENSION missing",
        ),
        ("NAME : t\nDIMENSION : 3\nNODE_COORD_SECTION\n", r"t.tsp:3: EDGE_WEIGHT_TYPE missing"),
        ("NAME : t\nEDGE_WEIGHT_SECTION\n", r"t.tsp:2: unsupported section EDGE_WEIGHT_SECTION"),
        ("NAME : t\njunk line\n", r"t.tsp:2: expected 'KEY : VALUE'"),
    ],
)
def test_tsplib_errors(tmp_path, text, message):
    with pytest.raises(InstanceError, match=message):
        read_instance(write(tmp_path, "t.tsp", text))


def test_missing_file_and_unknown_format(tmp_path):
    with pytest.raises(InstanceError, match="nope.txt: cannot read"):
        read_instance(tmp_path / "nope.txt")
    with pytest.raises(InstanceError, match="unknown format 'yaml'"):
        read_instance(write(tmp_path, "a.txt", TRIANGLE), format="yaml")


def test_instance_error_is_a_value_error_with_location(tmp_path):
    p = write(tmp_path, "w.txt", TRIANGLE + "1 q\n")
    with pytest.raises(ValueError) as info:
        read_raw(p)
    assert info.value.line == 4
    assert info.value.path == str(p)


def test_writes_are_atomic(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("crash mid-write")
    assert target.read_text() == "old\n"
    assert os.listdir(tmp_path) == ["out.txt"]
    with pytest.raises(InstanceError):
        write_instance(uniform(5, 1), tmp_path / "x.out", format="yaml")
    assert os.listdir(tmp_path) == ["out.txt"]
    write_instance(Instance("t", np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])), target)
    assert read_instance(target).n == 3
    assert sorted(os.listdir(tmp_path)) == ["out.txt"]


def test_read_edges_text_json_and_errors(tmp_path):
    assert read_edges(write(tmp_path, "e.txt", "# e\n0 1\n1,2\n"), 3).tolist() == [[0, 1], [1, 2]]
    doc = json.dumps({"edges": [[0, 1], [2, 0]]})
    assert read_edges(write(tmp_path, "e.json", doc), 3).tolist() == [[0, 1], [2, 0]]
    with pytest.raises(
        InstanceError,
        match=r"m.txt:2: edge \(1, 7\) references point 7, but the instance has points 0..2",
    ):
        read_edges(write(tmp_path, "m.txt", "0 1\n1 7\n"), 3)
    with pytest.raises(InstanceError, match=r"n.txt:1: edge \(-1, 0\) references point -1"):
        read_edges(write(tmp_path, "n.txt", "-1 0\n"), 3)
    with pytest.raises(InstanceError, match=r"s.txt:1: edge \(1, 1\) joins a point to itself"):
        read_edges(write(tmp_path, "s.txt", "1 1\n"), 3)
    with pytest.raises(InstanceError, match=r"f.txt:1: point indices must be integers"):
        read_edges(write(tmp_path, "f.txt", "0.5 1\n"), 3)
    with pytest.raises(InstanceError, match=r"j.json:edges\[1\]: expected \[i, j\]"):
        read_edges(write(tmp_path, "j.json", '{"edges": [[0, 1], [0]]}'), 3)


def test_bulk_parser_rounds_exactly_like_python_float(tmp_path):
    # Long, subnormal and halfway-looking decimals: numpy's bulk parser must
    # give the same bits as float(), which the line-by-line parser uses.
    rng = np.random.default_rng(0)
    # (within the accepted range 2^-142 <= |c| <= 2^201: subnormals are refused now)
    tokens = ["0.1", "1.793662034335766e-43", "1.79366203433576600000000000001e-43"]
    tokens += ["3.2138760885179806e60", "123456789012345678901234567890", "-0.0"]
    tokens += [f"{v:.25g}" for v in rng.uniform(-1e6, 1e6, 400)]
    tokens += [repr(float(v)) for v in rng.normal(0, 1e-3, 400)]
    tokens += ["3"] * ((-len(tokens)) % 2)
    pairs = list(zip(tokens[::2], tokens[1::2], strict=True))
    text = "".join(f"{a} {b}\n" for a, b in pairs) + "0 0.5\n7 -3\n"
    bulk = read_raw(write(tmp_path, "b.txt", text)).array()
    expected = np.array([[float(a), float(b)] for a, b in pairs] + [[0, 0.5], [7, -3]])
    assert bulk.tobytes() == expected.tobytes()
    csv_text = "x,y\n" + "".join(f"{a},{b}\n" for a, b in pairs)
    assert read_raw(write(tmp_path, "b.csv", csv_text)).array().tobytes() == expected[:-2].tobytes()


# The accepted range: 0 or 2^-142 <= |c| <= 2^201 (mwt._core.COORD_MIN, COORD_MAX).
finite = st.floats(min_value=-(2.0**201), max_value=2.0**201, allow_nan=False).filter(
    lambda v: v == 0 or abs(v) >= 2.0**-142
)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(finite, finite), min_size=1, max_size=30),
    st.sampled_from(["text", "csv", "tsplib", "json"]),
)
def test_any_finite_coordinates_round_trip_bit_for_bit(tmp_path_factory, coords, fmt):
    pts = np.array(coords, dtype=np.float64)
    path = tmp_path_factory.mktemp("rt") / "p.dat"
    path.write_text(format_instance(Instance("p", pts), fmt))
    assert read_raw(path, format=fmt).array().tobytes() == pts.tobytes()
