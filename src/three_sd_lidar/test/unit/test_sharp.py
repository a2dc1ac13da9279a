"""The Sharp equation on the thesis's calibration table, and the least-squares fit."""
import numpy as np
import pytest

from three_sd_lidar.sharp import THESIS_TABLE, SharpEquation, fit, thesis_two_point_fit

TABLE = np.array(THESIS_TABLE)


def test_thesis_coefficients_from_its_two_points():
    eq = thesis_two_point_fit()
    assert eq.slope == pytest.approx(163.994036, abs=1e-5)
    assert eq.offset == pytest.approx(1.000759, abs=1e-6)


def test_equation_on_the_thesis_table():
    eq = SharpEquation()
    distances = eq.distance_cm(TABLE[:, 1])
    # Exact through the two fitted points; elsewhere within 4.1 %, 5.4 % at 80 cm (the thesis
    # measured about 6 % there).
    assert distances[1] == pytest.approx(100.0, abs=0.01)
    assert distances[-1] == pytest.approx(320.0, abs=0.01)
    errors = np.abs(distances - TABLE[:, 0]) / TABLE[:, 0]
    assert errors[0] < 0.055 and np.all(errors[1:] < 0.041)


def test_no_distance_above_three_volts_or_below_the_offset():
    eq = SharpEquation()
    assert eq.distance_cm(3.01) == 0.0
    assert eq.distance_cm(1.0) == 0.0
    assert eq.distance_cm(3.0) == pytest.approx(163.99403636 / (3.0 - 1.000759))


def test_least_squares_fit_beats_the_two_point_fit():
    calibration = fit(THESIS_TABLE)
    two_point = fit(THESIS_TABLE).__class__(thesis_two_point_fit(), TABLE[:, 0], TABLE[:, 1])
    assert np.sum(calibration.residuals_v ** 2) < np.sum(two_point.residuals_v ** 2)


def test_fit_recovers_known_coefficients():
    rng = np.random.default_rng(7)
    distances = np.arange(80, 340, 20.0)
    voltages = 150.0 / distances + 0.9 + rng.normal(0, 1e-4, len(distances))
    eq = fit(list(zip(distances, voltages))).equation
    assert eq.slope == pytest.approx(150.0, rel=1e-2) and eq.offset == pytest.approx(0.9, abs=1e-3)


@pytest.mark.parametrize("table", [[(100, 2.6)], [(0, 2.0), (100, 2.6)], [(1, 2, 3)]])
def test_fit_rejects_bad_tables(table):
    with pytest.raises(ValueError):
        fit(table)


def test_calibration_tool_prints_coefficients_and_residuals(tmp_path, capsys):
    from three_sd_lidar.calibrate import main
    table = tmp_path / "table.txt"
    table.write_text("# distance voltage\n" + "\n".join(f"{d}, {150.0 / d + 0.9}" for d in (80, 120, 200, 300)))
    assert main([str(table)]) == 0
    out = capsys.readouterr().out
    assert "slope  150.000000" in out and "offset 0.900000" in out and "rms residual 0.00000 V" in out


def test_calibration_tool_names_the_bad_line(tmp_path, capsys):
    from three_sd_lidar.calibrate import main
    table = tmp_path / "table.txt"
    table.write_text("80 2.9\n100 volts\n")
    assert main([str(table)]) == 2
    assert "table.txt:2" in capsys.readouterr().err
