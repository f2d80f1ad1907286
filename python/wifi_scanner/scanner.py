"""The scan loop's decisions, without ROS: which tool to run, what to do when the card is busy,
and which readings are new (never publish a cached reading as a new one)."""

import subprocess
import time
from typing import Callable, List, NamedTuple, Optional, Sequence

from wifi_scanner.parsing import (AccessPoint, ScanBusy, ScanFailed, parse_iw_scan,
                                  parse_nmcli_list, valid_reading)

Runner = Callable[[Sequence[str]], str]


def run_command(command: Sequence[str], timeout: float = 20.0) -> str:
    """stdout and stderr of a command (iw writes its errors to stderr)."""
    completed = subprocess.run(list(command), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               timeout=timeout, check=False)
    return completed.stdout.decode("utf-8", "replace")


class ScanResult(NamedTuple):
    access_points: List[AccessPoint]
    stamp: float           # seconds (the clock given to Scanner), when the readings were taken
    source: str            # "iw" or "nmcli"


class Scanner:
    """One `scan()` per period. iw first (its "last seen" ages tell fresh from cached); on a
    permission or missing-tool failure, nmcli from then on. A busy card (-16) skips the turn.
    """

    def __init__(self, interface: str, runner: Runner = run_command,
                 clock: Callable[[], float] = time.time, max_age_ms: int = 3000,
                 use_iw: bool = True):
        self.interface = interface
        self.runner = runner
        self.clock = clock
        self.max_age_ms = max_age_ms
        self.use_iw = use_iw
        self._last_nmcli: Optional[frozenset] = None
        self.messages: List[str] = []  # what happened, for the node to log (throttled)

    def _note(self, message: str) -> None:
        self.messages.append(message)

    def scan(self) -> Optional[ScanResult]:
        """A result with only new readings, or None (busy, cached, nothing new, failed)."""
        if self.use_iw:
            try:
                return self._scan_iw()
            except ScanBusy as busy:
                self._note("iw: card busy (%s), skipping this scan" % busy)
                return None
            except (ScanFailed, OSError, subprocess.TimeoutExpired) as error:
                self._note("iw failed (%s); using nmcli from now on" % error)
                self.use_iw = False
        try:
            return self._scan_nmcli()
        except ScanBusy as busy:
            self._note("nmcli: scan not possible now (%s), skipping" % busy)
        except (ScanFailed, OSError, subprocess.TimeoutExpired) as error:
            self._note("nmcli failed: %s" % error)
        return None

    def _scan_iw(self) -> Optional[ScanResult]:
        output = self.runner(["iw", "dev", self.interface, "scan"])
        done = self.clock()
        fresh = []
        for ap in parse_iw_scan(output):
            if ap.age_ms is not None and ap.age_ms > self.max_age_ms:
                continue  # from the kernel's BSS cache: heard before this scan
            if valid_reading(ap):
                fresh.append(ap)
        if not fresh:
            self._note("iw: no access point heard in this scan (all cached or none)")
            return None
        ages = sorted(ap.age_ms for ap in fresh if ap.age_ms is not None)
        # The scan's stamp: when the median fresh reading was heard.
        median_age = ages[len(ages) // 2] / 1000.0 if ages else 0.0
        return ScanResult(fresh, done - median_age, "iw")

    def _scan_nmcli(self) -> Optional[ScanResult]:
        output = self.runner(["nmcli", "-t", "-f", "BSSID,SSID,FREQ,SIGNAL", "dev", "wifi",
                              "list", "ifname", self.interface, "--rescan", "yes"])
        done = self.clock()
        readings = [ap for ap in parse_nmcli_list(output) if valid_reading(ap)]
        if not readings:
            self._note("nmcli: no access point listed")
            return None
        signature = frozenset((ap.bssid, ap.rssi) for ap in readings)
        if signature == self._last_nmcli:
            # NetworkManager gave its cached list again (no new scan since the last one).
            self._note("nmcli: same list as the previous scan (cached), not published")
            return None
        self._last_nmcli = signature
        return ScanResult(readings, done, "nmcli")
