"""wifi_scanner parsing and scan decisions on recorded iw / nmcli output (test/data/wifi_scanner)."""
import os
import sys

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "python"))

from wifi_scanner.parsing import (ScanBusy, ScanFailed, nm_quality_to_dbm,  # noqa: E402
                                  parse_iw_scan, parse_nmcli_list)
from wifi_scanner.scanner import Scanner  # noqa: E402

DATA = os.path.join(ROOT, "test", "data", "wifi_scanner")


def recorded(name):
    with open(os.path.join(DATA, name), encoding="utf-8") as f:
        return f.read()


class Replay:
    """A command runner answering from recorded files, in order; records the commands."""

    def __init__(self, *files):
        self.files = list(files)
        self.commands = []

    def __call__(self, command):
        self.commands.append(list(command))
        return recorded(self.files.pop(0))


def test_iw_scan_parses_every_bss_with_its_age():
    aps = parse_iw_scan(recorded("iw_scan.txt"))
    assert [ap.bssid for ap in aps] == ["a4:2b:8c:01:02:03", "a4:2b:8c:01:02:04",
                                        "3c:84:6a:11:22:33", "00:1d:7e:aa:bb:cc"]
    assert aps[0].rssi == -47.0 and aps[0].frequency == 2412 and aps[0].age_ms == 120
    assert aps[1].frequency == 5180 and aps[1].ssid == "lab guest\u00e9"
    assert aps[2].age_ms == 13620
    assert aps[3].ssid == ""


def test_iw_busy_and_other_errors_raise():
    with pytest.raises(ScanBusy):
        parse_iw_scan(recorded("iw_scan_busy.txt"))
    with pytest.raises(ScanFailed):
        parse_iw_scan(recorded("iw_scan_not_permitted.txt"))


def test_scanner_publishes_only_fresh_iw_readings():
    scanner = Scanner("wlp2s0", runner=Replay("iw_scan.txt"), clock=lambda: 1000.0)
    result = scanner.scan()
    assert result.source == "iw"
    # The printer was last seen 13.6 s ago: a cached entry, not part of this scan.
    assert [ap.bssid for ap in result.access_points] == [
        "a4:2b:8c:01:02:03", "a4:2b:8c:01:02:04", "00:1d:7e:aa:bb:cc"]
    assert result.stamp == pytest.approx(1000.0 - 0.120)  # median age of the fresh readings


def test_scanner_survives_a_busy_card_and_scans_again():
    replay = Replay("iw_scan_busy.txt", "iw_scan.txt")
    scanner = Scanner("wlp2s0", runner=replay, clock=lambda: 10.0)
    assert scanner.scan() is None
    assert any("busy" in m for m in scanner.messages)
    assert scanner.use_iw  # busy is temporary: iw again next time
    assert scanner.scan() is not None
    assert replay.commands[1][:3] == ["iw", "dev", "wlp2s0"]


def test_scanner_does_not_publish_a_cached_iw_result():
    scanner = Scanner("wlp2s0", runner=Replay("iw_scan_cached.txt"), clock=lambda: 10.0)
    assert scanner.scan() is None
    assert any("cached" in m for m in scanner.messages)


def test_nmcli_list_unescapes_and_converts_quality_to_dbm():
    aps = parse_nmcli_list(recorded("nmcli_list.txt"))
    assert [ap.bssid for ap in aps][0] == "a4:2b:8c:01:02:03"
    assert aps[0].rssi == -50.0 and aps[0].frequency == 2412
    assert aps[1].rssi == nm_quality_to_dbm(58) == -71.0
    assert aps[2].ssid == "cafe:bar"
    assert aps[3].ssid == ""


def test_scanner_falls_back_to_nmcli_and_skips_its_cached_list():
    replay = Replay("iw_scan_not_permitted.txt", "nmcli_list.txt", "nmcli_list_cached.txt",
                    "nmcli_rescan_refused.txt")
    scanner = Scanner("wlp2s0", runner=replay, clock=lambda: 5.0)
    first = scanner.scan()
    assert first is not None and first.source == "nmcli" and len(first.access_points) == 4
    assert not scanner.use_iw
    assert replay.commands[1][:5] == ["nmcli", "-t", "-f", "BSSID,SSID,FREQ,SIGNAL", "dev"]
    assert scanner.scan() is None  # the same list again: NetworkManager's cache
    assert any("cached" in m for m in scanner.messages)
    assert scanner.scan() is None  # rescan refused right after the previous one
    assert any("not possible now" in m for m in scanner.messages)


def test_scanner_falls_back_to_nmcli_when_iw_is_not_installed():
    def runner(command):
        if command[0] == "iw":
            raise FileNotFoundError(2, "No such file or directory", "iw")
        return recorded("nmcli_list.txt")

    scanner = Scanner("wlp2s0", runner=runner, clock=lambda: 7.0)
    result = scanner.scan()
    assert result is not None and result.source == "nmcli" and result.stamp == 7.0
    assert not scanner.use_iw
    assert any("iw failed" in m for m in scanner.messages)
