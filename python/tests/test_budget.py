"""sextant.budget_* against `sextant budget … --json` on the same inputs: the dicts equal the
CLI's JSON (both come from sextant_pipeline::budget::json), and bad input raises SextantError."""

import json

import pytest

import sextant


def cli_json(cli, *args):
    return json.loads(cli("budget", *map(str, args), "--json").stdout)


def test_ins_equals_the_cli(cli):
    ref = cli_json(cli, "ins", "--grade", "tactical", "--times", "1,60,3600", "--turn-rate-deg-s", "10")
    got = sextant.budget_ins("tactical", [1.0, 60.0, 3600.0], turn_rate_deg_s=10.0)
    assert got == ref
    assert got["horizontal"]["position_error_m"][-1] > got["horizontal"]["position_error_m"][0] > 0


@pytest.mark.parametrize("kwargs, flags", [
    ({}, []),
    ({"sbas": True, "pdop": 1.8}, ["--sbas", "--dop", "1.8"]),
    ({"sky": [(0, 90), (0, 20), (120, 20), (240, 20)]}, ["--sky", "0:90,0:20,120:20,240:20"]),
    ({"lat_deg": 45.0, "lon_deg": 7.0, "mask_deg": 10.0}, ["--lat-deg", "45", "--lon-deg", "7", "--mask-deg", "10"]),
])
def test_gnss_equals_the_cli(cli, kwargs, flags):
    got = sextant.budget_gnss(**kwargs)
    assert got == cli_json(cli, "gnss", *flags)
    # Table 3.3's standalone terms give a UERE of 6.05 m (root-sum-square).
    if not kwargs:
        assert got["uere_m"] == pytest.approx(6.049, abs=1e-3)


def test_heading_equals_the_cli(cli):
    args = dict(baseline_m=1.0, rel_pos_err_m=0.005, gyro_bias_deg_hr=0.1, lat_deg=45.0)
    flags = ["--baseline-m", "1.0", "--rel-pos-err-m", "0.005", "--gyro-bias-deg-hr", "0.1", "--lat-deg", "45"]
    assert sextant.budget_heading(**args) == cli_json(cli, "heading", *flags)
    with pytest.raises(sextant.SextantError, match="give --baseline-m"):
        sextant.budget_heading()


def test_serial_equals_the_cli(cli):
    got = sextant.budget_serial("VNINS@50,VNIMU@200", baud=921600, framing="8N1", bandwidth_hz=100.0)
    assert got == cli_json(cli, "serial", "--baud", "921600", "--framing", "8N1",
                           "--messages", "VNINS@50,VNIMU@200", "--bandwidth-hz", "100")
    assert got["fits"] and "latency_ms" in got["streams"][0]
    # At 115200 baud the set does not fit: a result in Python (the CLI exits 1).
    assert not sextant.budget_serial("VNINS@50,VNIMU@200")["fits"]


def test_rf_equals_the_cli(cli):
    got = sextant.budget_rf(28.0, cables=["lmr240:10"], connectors=["sma", "sma"], splitter_outputs=2)
    assert got == cli_json(cli, "rf", "--lna-gain-db", "28", "--cable", "lmr240:10",
                           "--connectors", "sma,sma", "--splitter-outputs", "2")
    # A 2-way splitter costs 3 dB in the pipeline's model (primer section 4.5.2).
    assert got["splitter_loss_db"] == 3.0 and got["margin_db"] > 0


def test_bad_input_raises():
    with pytest.raises(sextant.SextantError, match="one of pdop, sky"):
        sextant.budget_gnss(pdop=2.0, lat_deg=45.0, lon_deg=7.0)
    with pytest.raises(sextant.SextantError, match="lat_deg and lon_deg together"):
        sextant.budget_gnss(lat_deg=45.0)
    with pytest.raises(sextant.SextantError):
        sextant.budget_serial("NOT-A-MESSAGE")
    with pytest.raises(sextant.SextantError):
        sextant.budget_rf(28.0, cables=["coax"])
