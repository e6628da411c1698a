"""Profile readers: CSV units, resampling, clear errors, and an OpenCRG file
written here that reads back."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quartercar.errors import InputFileError, ParameterError, QuartercarWarning
from quartercar.road.profiles import RoadProfile
from quartercar.road.readers import read_crg, read_csv, read_profile_data


def _write(path, rows, header="distance,height"):
    lines = ([header] if header else []) + [f"{a!r},{b!r}" for a, b in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_mm_and_m_agree(tmp_path):
    x = 0.1 * np.arange(200)
    h = 0.004 * np.sin(x)
    m = read_csv(_write(tmp_path / "m.csv", zip(x.tolist(), h.tolist(), strict=True)))
    mm = read_csv(
        _write(tmp_path / "mm.csv", zip(x.tolist(), (1000 * h).tolist(), strict=True)), "mm"
    )
    assert np.allclose(m.height, h, rtol=0, atol=1e-15)
    assert np.allclose(mm.height, h, rtol=1e-12, atol=1e-15)
    assert m.spacing == pytest.approx(0.1) and not m.resampled
    with pytest.raises(ParameterError, match="height_unit"):
        read_csv(tmp_path / "m.csv", "cm")


def test_non_uniform_spacing_is_resampled_linearly(tmp_path):
    rng = np.random.default_rng(1)
    x = np.cumsum(rng.uniform(0.05, 0.15, 400))
    h = 0.01 + 0.002 * x  # linear: linear interpolation reproduces it exactly
    d = read_csv(_write(tmp_path / "nu.csv", zip(x.tolist(), h.tolist(), strict=True)))
    assert d.resampled
    step = np.diff(d.distance)
    assert np.allclose(step, np.median(np.diff(x)), rtol=1e-12)
    assert d.distance[0] == x[0] and d.distance[-1] <= x[-1] + 1e-12
    assert x[-1] - d.distance[-1] < d.spacing
    assert np.allclose(d.height, 0.01 + 0.002 * d.distance, rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("distance,height\n0,0\n1,0\n2,nan\n3,0\n", r"bad\.csv:4: .*finite.*gap"),
        ("distance,height\n0,0\n1,\n2,0\n3,0\n", r"bad\.csv:3: empty cell"),
        ("0,0\n1,0\n0.5,0\n3,0\n", r"bad\.csv:3: distance must increase"),
        ("0,0\n1,0\n2,0\n", r"bad\.csv: a road profile needs at least 4 points"),
        ("0,0\n1,0,5\n2,0\n3,0\n", r"bad\.csv:2: expected 2 columns"),
        ("0,0\n1,abc\n2,0\n3,0\n", r"bad\.csv:2: expected two numbers 'distance, height'"),
        ("0,0\n1,0\n2,0\n30,0\n31,0\n", r"bad\.csv:4: distance jumps from 2 to 30 m.*gap"),
        ("", r"at least 4 points"),
    ],
)
def test_csv_errors_name_file_line_and_form(tmp_path, text, match):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(InputFileError, match=match):
        read_csv(f)


def test_comments_blank_lines_and_crlf(tmp_path):
    f = tmp_path / "c.csv"
    f.write_bytes(b"# run 3\r\ndistance,height\r\n0,0.01\r\n\r\n0.5,0.02\r\n1,0.03\r\n1.5,0.04\r\n")
    d = read_csv(f)
    assert np.allclose(d.height, [0.01, 0.02, 0.03, 0.04]) and d.spacing == 0.5
    with pytest.raises(InputFileError, match="cannot read"):
        read_csv(tmp_path / "none.csv")


def test_from_csv_uses_the_reader(tmp_path):
    x = 0.2 * np.arange(100)
    f = _write(tmp_path / "p.csv", zip(x.tolist(), (5 + 0 * x).tolist(), strict=True))
    prof = RoadProfile.from_csv(f, height_unit="mm")
    assert prof.length == pytest.approx(19.8) and np.allclose(prof.height(x), 0.0)


def _crg_text(u0, du, columns, values, fmt="LRFI", missing=()):
    width = 20 if fmt == "LDFI" else 10
    per = 80 // width
    head = [
        "$CT",
        "written by the quartercar tests",
        "$",
        "$ROAD_CRG",
        f"REFERENCE_LINE_START_U = {u0}",
        f"REFERENCE_LINE_INCREMENT = {du}   ! step along u",
        "$",
        "$KD_Definition",
        f"#:{fmt}",
        *[f"D:long section at v = {v:.3f},m" for v in columns],
        "$",
        "$$$$",
    ]
    rows = []
    for i, row in enumerate(values):
        cells = [
            "*missing*".rjust(width) if (i, j) in missing else f"{val:{width}.{width - 3}f}"
            for j, val in enumerate(row)
        ]
        for s in range(0, len(cells), per):
            rows.append("".join(cells[s : s + per]))
    return "\n".join(head + rows) + "\n"


def test_opencrg_round_trip(tmp_path):
    u0, du, n = 5.0, 0.25, 120
    u = u0 + du * np.arange(n)
    centre = 0.003 * np.sin(u) - 0.0123
    cols = [-1.0, -0.5, 0.0, 0.5, 1.0]
    values = np.column_stack([centre + 0.01 * v for v in cols])
    values[np.arange(n) % 7 == 0, 2] *= -1  # negative numbers run into the previous field
    f = tmp_path / "road.crg"
    f.write_text(_crg_text(u0, du, cols, values, missing={(3, 0), (4, 4)}))
    d = read_crg(f)
    assert np.allclose(d.distance, u) and d.spacing == du
    assert np.allclose(d.height, values[:, 2], rtol=0, atol=1e-7)
    prof = RoadProfile.from_file(f)
    assert prof.start == u0 and prof.length == pytest.approx(du * (n - 1))
    # comments: '*' starts a comment line, '!' an inline comment
    text = f.read_text().replace("$ROAD_CRG", "* a block comment\n$ROAD_CRG ! road parameters")
    g = tmp_path / "commented.crg"
    g.write_text(text.replace("#:LRFI", "* REFERENCE_LINE_INCREMENT = 9\n#:LRFI ! plain text"))
    assert np.array_equal(read_crg(g).height, d.height)


def test_opencrg_wrapped_rows_and_double_format(tmp_path):
    n = 40
    cols = [-2.0 + 0.5 * j for j in range(9)]  # 9 channels: rows wrap after 8 fields
    vals = np.random.default_rng(2).normal(size=(n, 9)) * 1e-3
    f = tmp_path / "wrap.crg"
    f.write_text(_crg_text(0.0, 0.1, cols, vals))
    assert np.allclose(read_crg(f).height, vals[:, 4], atol=1e-7)
    g = tmp_path / "double.crg"
    g.write_text(_crg_text(0.0, 0.1, cols, vals, fmt="LDFI"))
    assert np.allclose(read_profile_data(g).height, vals[:, 4], atol=1e-15)


def test_opencrg_errors(tmp_path):
    vals = np.zeros((20, 3))
    f = tmp_path / "gap.crg"
    f.write_text(_crg_text(0.0, 0.5, [-1.0, 0.0, 1.0], vals, missing={(6, 1)}))
    with pytest.raises(InputFileError, match=r"gap\.crg:\d+: .*finite.*gap"):
        read_crg(f)
    b = tmp_path / "bin.crg"
    b.write_text(_crg_text(0.0, 0.5, [0.0], vals[:, :1]).replace("#:LRFI", "#:KRBI"))
    with pytest.raises(InputFileError, match="binary OpenCRG"):
        read_crg(b)
    h = tmp_path / "nohead.crg"
    h.write_text("$CT\nno sections\n$\n 0.0000000\n")
    with pytest.raises(InputFileError, match=r"\$\$\$\$"):
        read_crg(h)
    no_inc = tmp_path / "noinc.crg"
    no_inc.write_text(f.read_text().replace("REFERENCE_LINE_INCREMENT", "X"))
    with pytest.raises(InputFileError, match="REFERENCE_LINE_INCREMENT"):
        read_crg(no_inc)
    with pytest.raises(ParameterError, match="OpenCRG heights are in m"):
        read_profile_data(f, "mm")


def test_csv_reader_on_a_million_rows(tmp_path):
    """A large file is read whole (its speed is a row of benchmarks/run.py)."""
    n = 1_000_000
    x = 0.01 * np.arange(n)
    h = 1e-3 * np.sin(0.7 * x)
    f = tmp_path / "big.csv"
    np.savetxt(f, np.column_stack([x, h]), delimiter=",", fmt="%.6f", header="distance,height")
    d = read_csv(f)
    assert d.height.size == n and not d.resampled
    assert math.isclose(d.spacing, 0.01, rel_tol=1e-9)


# the independent reference of the header tests: the same profile written in m, plain
_X = 0.1 * np.arange(200)
_H = 0.004 * np.sin(_X) + 0.002 * np.cos(3.1 * _X)


def _fmt(v: float, decimal: str) -> str:
    return repr(float(v)).replace(".", decimal)


@pytest.mark.parametrize(
    ("header", "sep", "decimal", "height_first", "x_scale", "h_scale"),
    [
        ("distance_m,height_mm", ",", ".", False, 1, 1000),
        ("Distance [m];Height [mm]", ";", ",", False, 1, 1000),  # decimal commas
        ("x (m)\tz (mm)", "\t", ".", False, 1, 1000),
        ("height_mm,distance_m", ",", ".", True, 1, 1000),  # the other order, read by name
        ("z mm;x m", ";", ".", True, 1, 1000),
        ("distance_mm height_m", " ", ".", False, 1000, 1),
        ("h [um], x [km]", ",", ".", True, 1e-3, 1e6),
        ("distance;height", ";", ".", False, 1, 1),  # semicolons without units
    ],
)
def test_header_names_units_order_and_delimiter(
    tmp_path, header, sep, decimal, height_first, x_scale, h_scale
):
    rows = []
    for a, b in zip(_X * x_scale, _H * h_scale, strict=True):
        pair = (b, a) if height_first else (a, b)
        rows.append(sep.join(_fmt(v, decimal) for v in pair))
    f = tmp_path / "p.csv"
    f.write_text("\n".join([header, *rows]) + "\n")
    d = read_csv(f)
    np.testing.assert_allclose(d.distance, _X, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(d.height, _H, rtol=1e-12, atol=1e-15)
    # a unit given that agrees with the header's is accepted
    if h_scale == 1000:
        np.testing.assert_allclose(read_csv(f, "mm").height, _H, rtol=1e-12, atol=1e-15)


def test_a_height_unit_that_contradicts_the_header_is_refused(tmp_path):
    f = tmp_path / "mm.csv"
    f.write_text("distance_m,height_mm\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in
                                                    zip(_X, 1000 * _H, strict=True)))  # fmt: skip
    with pytest.raises(
        ParameterError, match=r"header names the heights in mm.*height unit given is m"
    ):
        read_csv(f, "m")


def test_heights_in_mm_read_as_m_are_flagged(tmp_path):
    f = tmp_path / "plain.csv"
    f.write_text("distance,height\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in
                                               zip(_X, 1000 * _H, strict=True)))  # fmt: skip
    with pytest.warns(QuartercarWarning, match="heights look like mm: pass --height-unit mm"):
        read_csv(f)
    np.testing.assert_allclose(read_csv(f, "mm").height, _H, rtol=1e-12)  # no warning


def test_semicolons_with_an_extra_column_name_the_delimiter(tmp_path):
    f = tmp_path / "semi.csv"
    f.write_text("0;0\n1;0;5\n2;0\n3;0\n")
    with pytest.raises(InputFileError, match=r"semi\.csv:2: expected 2 columns.*semicolons"):
        read_csv(f)


def test_a_five_row_profile_names_the_file_in_classify(tmp_path, capsys):
    from quartercar.cli import main

    f = tmp_path / "five_rows.csv"
    f.write_text("distance,height\n" + "".join(f"{0.1 * i:g},0.00{i}\n" for i in range(5)))
    assert main(["classify", str(f)]) == 2
    err = capsys.readouterr().err
    assert "five_rows.csv: 5 samples (0.4 m at a 0.1 m step)" in err
    assert "at least 8" in err and "longer profile" in err
