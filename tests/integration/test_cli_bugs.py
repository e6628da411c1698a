"""Regression tests of the bugs of issue 11 found by trying the CLI as a new user."""

from __future__ import annotations

import json
import shutil

import pytest

from quartercar.cli import main
from quartercar.cli.args import build_parser
from quartercar.cli.inputs import _load, _weight_pair
from quartercar.parameters import paper_case


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# -- 1: --weights on the single-pair commands -------------------------------


def test_readme_sensitivity_with_weights(capsys) -> None:
    argv = "sensitivity --model linear --road C --speed 60 --weights 0.4 0.6 --json".split()
    code, out, err = _run(capsys, *argv)
    assert code == 0, err
    assert json.loads(out)["weights"] == [0.4, 0.6]


@pytest.mark.parametrize("command", ["sensitivity", "friction", "confidence", "asymmetric"])
def test_one_weight_pair_reaches_the_study(command: str) -> None:
    args = build_parser().parse_args(
        [command, "--road", "B", "--speed", "30", "--weights", "0.4", "0.6"]
    )
    study = _load(args).study
    assert study.weights == ((0.4, 0.6),)
    assert _weight_pair(args, study) == (0.4, 0.6)


# -- 5: the weights of a set sum to 1 ----------------------------------------


@pytest.mark.parametrize(
    "argv",
    [
        "optimize --model linear --road C --speed 60 --weights 0.7 0.7",
        "sensitivity --model linear --road C --speed 60 --weights 0.7 0.7",
        "friction --road B --speed 30 --weights 0.7 0.7",
        "confidence --road B --speed 30 --weights 0.7 0.7",
        "asymmetric --road B --speed 30 --weights 0.7 0.7",
    ],
)
def test_weights_not_summing_to_one_are_refused(capsys, argv: str) -> None:
    code, _, err = _run(capsys, *argv.split())
    assert code == 2
    assert len(err.strip().splitlines()) == 1
    assert "--weights" in err


def test_study_api_refuses_weights_not_summing_to_one() -> None:
    from quartercar.errors import ParameterError
    from quartercar.fields import WEIGHT_SUM_TOLERANCE
    from quartercar.parameters import Study

    Study(weights=((0.3, 0.7 + WEIGHT_SUM_TOLERANCE / 2),))
    with pytest.raises(ParameterError, match=r"w_k \+ w_b must equal 1"):
        Study(weights=((0.7, 0.7),))
    with pytest.raises(ParameterError, match=r"w_k \+ w_b must equal 1"):
        Study(weights=((0.3, 0.7 + 10 * WEIGHT_SUM_TOLERANCE),))


# -- 12: warnings are one clean line ------------------------------------------


def test_no_compiler_warning_is_one_clean_line(tmp_path) -> None:
    import os
    import subprocess
    import sys

    env = {**os.environ, "CC": str(tmp_path / "no-such-cc"), "QUARTERCAR_CACHE_DIR": str(tmp_path)}
    argv = "simulate --road B --speed 60 --length 200 --friction 0 --json".split()
    proc = subprocess.run(
        [sys.executable, "-m", "quartercar.cli", *argv],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert lines and all(line.startswith("quartercar: warning: ") for line in lines)
    assert any("no C compiler found" in line for line in lines)


# -- 2: [road] sets the study's road -----------------------------------------


def _toml(tmp_path, text: str) -> str:
    path = tmp_path / "car.toml"
    path.write_text(text)
    return str(path)


def test_road_table_sets_the_roads_of_every_study(tmp_path, capsys) -> None:
    from quartercar.parameters.loader import load_params

    path = _toml(tmp_path, '[road]\nclass = "D"\n')
    assert load_params(path).study.road_names == ("D",)  # sweep, optimize, paper read these
    for command in ("sweep", "optimize"):
        code, out, err = _run(capsys, command, "--params", path, "--speed", "60", "--json")
        assert code == 0, err
        assert {r["road"] for r in json.loads(out)["results"]} == {"D"}


def test_road_class_disagreeing_with_study_roads_names_both(tmp_path, capsys) -> None:
    path = _toml(tmp_path, '[road]\nclass = "D"\n[study]\nroads = ["B", "C"]\n')
    code, _, err = _run(capsys, "sweep", "--params", path)
    assert code == 2
    assert "road.class" in err and "study.roads" in err and len(err.splitlines()) == 1


def test_road_flag_overriding_the_file_warns(tmp_path, capsys) -> None:
    path = _toml(tmp_path, '[road]\nclass = "D"\n')
    code, _, err = _run(capsys, "sweep", "--params", path, "--road", "B", "--speed", "60")
    assert code == 0
    assert err.startswith("quartercar: warning: --road B overrides")
    code, _, err = _run(capsys, "sweep", "--params", path, "--road", "D", "--speed", "60")
    assert code == 0 and err == ""


# -- 4: Qz depends on the speeds studied together, and says so ----------------


@pytest.mark.parametrize("command", ["sweep", "optimize", "asymmetric"])
def test_help_explains_the_qz_normalisation(capsys, command: str) -> None:
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "all the speeds studied together" in text


def test_optimize_text_names_the_speeds_of_the_shift(capsys) -> None:
    argv = "optimize --model linear --road D --speed 30 --speed 60".split()
    code, out, _ = _run(capsys, *argv)
    assert code == 0 and "speeds studied together (30, 60 km/h" in out


# -- 6: bad output paths are input errors (exit 2, one line) ------------------


def _bad_paths(tmp_path) -> dict[str, list[str]]:
    a_file = tmp_path / "a_file"
    a_file.write_text("not a directory")
    case = "sensitivity --model linear --road C --speed 60".split()
    return {
        "out_is_a_file": [*case, "--out", str(a_file)],
        "out_not_creatable": [*case, "--out", str(a_file / "sub")],
        "plot_unknown_format": [*case, "--plot", str(tmp_path / "t.xyz")],
        "paper_out_is_a_file": ["paper", "--quick", "--out", str(a_file)],
    }


@pytest.mark.parametrize(
    "which", ["out_is_a_file", "out_not_creatable", "plot_unknown_format", "paper_out_is_a_file"]
)
def test_bad_output_path_exits_2_with_one_line(tmp_path, capsys, which: str) -> None:
    argv = _bad_paths(tmp_path)[which]
    code, out, err = _run(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1
    assert err.startswith(
        "quartercar: error: --out " if "out" in which else "quartercar: error: --plot"
    )
    assert not (tmp_path / "t.xyz").exists()


# -- 9: a truncated library in the cache is rebuilt, not loaded (was SIGBUS) ---


def test_simulate_survives_a_truncated_cached_library(tmp_path) -> None:
    import os
    import subprocess
    import sys

    if shutil.which(os.environ.get("CC") or "gcc") is None:
        pytest.skip("no C compiler")
    cache = tmp_path / "cache"
    cache.mkdir(mode=0o700)
    env = {**os.environ, "QUARTERCAR_CACHE_DIR": str(cache)}
    case = "simulate --road B --length 200 --json".split()
    argv = [sys.executable, "-m", "quartercar.cli", *case]
    first = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=600)
    assert first.returncode == 0, first.stderr
    libs = list(cache.glob("*.so"))
    assert libs
    for lib in libs:
        with lib.open("r+b") as fh:
            fh.truncate(1000)
    again = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, (again.returncode, again.stderr)
    assert "does not match its sha256" in again.stderr
    sigmas = ("sigma_a", "sigma_F", "sigma_uz")
    assert [json.loads(again.stdout)[k] for k in sigmas] == [
        json.loads(first.stdout)[k] for k in sigmas
    ]


# -- 8: meaningless runs do not pass silently ----------------------------------


def test_too_short_statistics_window_names_length(capsys) -> None:
    from quartercar.models.linear import natural_frequencies
    from quartercar.response.timedomain.run import MIN_STAT_PERIODS

    v = paper_case().vehicle
    f01 = natural_frequencies(v.m1, v.m2, v.k1, v.k2)[0] / (2 * 3.141592653589793)
    shortest = MIN_STAT_PERIODS / f01 * 60 / 3.6  # [m] at 60 km/h (periodic road: no settling)
    code, _, err = _run(capsys, "simulate", "--length", "1")
    assert code == 2 and len(err.splitlines()) == 1 and "--length" in err
    code, _, err = _run(capsys, "simulate", "--length", f"{0.98 * shortest:.6g}")
    assert code == 2
    code, _, err = _run(capsys, "simulate", "--length", f"{1.02 * shortest:.6g}", "--json")
    assert code == 0, err


def test_lift_off_warns(capsys) -> None:
    from quartercar.response.timedomain.run import LIFT_OFF_WARN

    for road, speed, bouncing in (("H", "120", True), ("B", "60", False)):
        argv = ["simulate", "--road", road, "--speed", speed, "--length", "400", "--json"]
        code, out, err = _run(capsys, *argv)
        assert code == 0
        assert (json.loads(out)["lift_off_fraction"] > LIFT_OFF_WARN) is bouncing
        assert ("quartercar: warning: the tyre leaves the road" in err) is bouncing


def test_optimum_on_the_gamma_bound_is_flagged(capsys) -> None:
    case = "optimize --model linear --road C --speed 60 --weights 0.5 0.5".split()
    code, out, _ = _run(capsys, *case, "--gamma-max", "0.25", "--json")
    (rec,) = json.loads(out)["results"]
    assert code == 0 and rec["on_bound"] is True and rec["gamma"] == pytest.approx(0.25)
    _, text, _ = _run(capsys, *case, "--gamma-max", "0.25")
    assert "ON THE BOUND" in text
    _, out, _ = _run(capsys, *case, "--json")
    (rec,) = json.loads(out)["results"]
    assert rec["on_bound"] is False


def test_nonlinear_infeasible_case_is_answered_like_the_linear_one(capsys) -> None:
    """Road G at 30 km/h: no gamma meets the travel limit; sigma_uz(gamma) is rough."""
    case = "--road G --speed 30 --weights 0.5 0.5 --json".split()
    for model in ("linear", "nonlinear"):
        extra = ["--length", "300"] if model == "nonlinear" else []
        code, out, err = _run(capsys, "optimize", "--model", model, *case, *extra)
        assert code == 0, err
        (rec,) = json.loads(out)["results"]
        assert rec["feasible"] is False
        sweep_case = [a for a in case if a not in ("--weights", "0.5")]
        _, grid, _ = _run(capsys, "sweep", "--model", model, *sweep_case, *extra)
        closest = min(r["sigma_uz"] for r in json.loads(grid)["results"])
        assert rec["sigma_uz"] <= closest * (1 + 1e-6)  # at least as close as the grid


def test_sigma_F_on_an_unlimited_band_with_c2_warns(tmp_path, capsys) -> None:
    from quartercar.response.spectral import SpectralSettings

    path = tmp_path / "white.toml"
    path.write_text(
        "[vehicle]\nm1 = 578.0\nm2 = 69.5\nk1 = 4e4\nk2 = 2e5\nc2 = 150.0\n"
        'contact_length = 0.0\n[road]\nclass = "C"\nwavelength_min = 0.0\n'
        'wavelength_max = "inf"\nband_hz = "inf"\n'
    )
    code, _, err = _run(
        capsys, "sweep", "--model", "linear", "--params", str(path), "--speed", "60"
    )
    assert code == 0
    ceiling = SpectralSettings().omega_ceiling
    assert "sigma_F is infinite" in err and f"{ceiling:g} rad/s" in err


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        ("sweep --speed 30000", "--speed expects a positive number up to 500 km/h"),
        ("simulate --speed 30000", "--speed expects a positive number up to 500 km/h"),
        ("sweep --jobs 0", "--jobs expects a positive integer, got '0'"),
        ("sweep --jobs -1", "--jobs expects a positive integer, got '-1'"),
        ("pareto --n-weights 1", "--n-weights expects an integer of at least 2"),
        ("confidence --realisations 1", "--realisations expects an integer of at least 2"),
        ("asymmetric --n-ratio 2", "--n-ratio expects an integer of at least 3"),
        ("confidence --road B --speed 30 --length 300", "not --length"),
        ("friction --road B --speed 30 --friction 10", "--friction is swept by this command"),
    ],
)
def test_messages_name_the_flag(capsys, argv: str, fragment: str) -> None:
    try:
        code, _, err = _run(capsys, *argv.split())
    except SystemExit as exc:  # argparse's own errors
        code, err = exc.code, capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert fragment in err
    assert "n_weights" not in err and "n_realisations" not in err and "n_ratio" not in err


def test_friction_help_does_not_list_friction(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["friction", "--help"])
    out = capsys.readouterr().out
    assert "--friction " not in out and "--friction-max" in out
    with pytest.raises(SystemExit):
        main(["confidence", "--help"])
    assert "--length " not in capsys.readouterr().out


def test_toml_type_error_names_the_file_once(tmp_path, capsys) -> None:
    path = tmp_path / "car.toml"
    path.write_text('[vehicle]\nm1 = "heavy"\nm2 = 69.5\nk1 = 4e4\nk2 = 2e5\nc2 = 150\n')
    code, _, err = _run(capsys, "sweep", "--params", str(path))
    assert code == 2 and err.count(str(path)) == 1 and "vehicle.m1 (line 2)" in err


def test_empty_band_asks_for_a_lower_speed() -> None:
    from quartercar.errors import ParameterError
    from quartercar.parameters import Road
    from quartercar.response.spectral import spectral_params

    road = Road(sd0=16e-6, wavelength_max=100.0, band_hz=0.1)  # 0.1 Hz at 100 m: 36 km/h
    limit = road.band_hz * road.wavelength_max * 3600 / 1000  # [km/h]
    spectral_params(paper_case().vehicle, road, 0.95 * limit)  # a band remains
    with pytest.raises(ParameterError, match="expected a speed below"):
        spectral_params(paper_case().vehicle, road, 1.05 * limit)


def test_ctrl_c_in_a_solve_shows_no_casadi_warning(capsys) -> None:
    import casadi as ca

    from quartercar.errors import guarded
    from quartercar.optimize.nlp import run_ipopt

    class Interrupted(ca.Callback):
        def __init__(self) -> None:
            ca.Callback.__init__(self)
            self.construct("interrupted", {"enable_fd": True})

        def get_n_in(self) -> int:
            return 1

        def get_n_out(self) -> int:
            return 1

        @guarded
        def eval(self, arg):
            raise KeyboardInterrupt

    cb = Interrupted()
    x = ca.MX.sym("x")
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"}
    opts["ipopt.hessian_approximation"] = "limited-memory"
    solver = ca.nlpsol("interrupted_nlp", "ipopt", {"x": x, "f": cb(x) ** 2}, opts)
    with pytest.raises(KeyboardInterrupt):
        run_ipopt(solver, x0=1.0)
    captured = capsys.readouterr()
    assert "KeyboardInterruptException" not in captured.err + captured.out
