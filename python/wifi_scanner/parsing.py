"""Parsers of `iw dev IF scan` and `nmcli -t -f BSSID,SSID,FREQ,SIGNAL dev wifi list`."""

import re
from typing import List, NamedTuple, Optional

BSSID_RE = re.compile(r"^[0-9a-f]{2}(:[0-9a-f]{2}){5}$")


class AccessPoint(NamedTuple):
    bssid: str        # six lower-case hex pairs joined by ':'
    ssid: str
    frequency: int    # MHz
    rssi: float       # dBm
    age_ms: Optional[int] = None  # iw's "last seen: N ms ago"; None when the tool does not say


class ScanBusy(Exception):
    """The card is busy (scan already running, -16 EBUSY): try again later."""


class ScanFailed(Exception):
    """The tool failed for another reason (permission, no such device, ...)."""


def _iw_unescape(text: str) -> str:
    # iw prints non-printable SSID bytes as \xHH.
    raw = re.sub(r"\\x([0-9a-fA-F]{2})", lambda m: chr(int(m.group(1), 16)), text)
    return raw.encode("latin-1", "replace").decode("utf-8", "replace")


def check_iw_errors(output: str) -> None:
    """Raises ScanBusy / ScanFailed on iw's 'command failed: ... (-N)' lines."""
    match = re.search(r"command failed: (.*)\((-?\d+)\)", output)
    if not match:
        return
    code = int(match.group(2))
    if code == -16:
        raise ScanBusy(match.group(1).strip())
    raise ScanFailed("iw: %s(%d)" % (match.group(1), code))


def parse_iw_scan(output: str) -> List[AccessPoint]:
    """Every BSS of an `iw dev IF scan` output (including cached ones; see age_ms)."""
    check_iw_errors(output)
    access_points = []
    current = None

    def flush():
        if current and current.get("bssid") and current.get("rssi") is not None:
            access_points.append(AccessPoint(current["bssid"], current.get("ssid", ""),
                                             current.get("frequency", 0), current["rssi"],
                                             current.get("age_ms")))

    for line in output.splitlines():
        bss = re.match(r"^BSS ([0-9A-Fa-f:]{17})", line)
        if bss:
            flush()
            current = {"bssid": bss.group(1).lower()}
            continue
        if current is None:
            continue
        stripped = line.strip()
        if stripped.startswith("freq:"):
            current["frequency"] = int(round(float(stripped.split(":", 1)[1])))
        elif stripped.startswith("signal:"):
            current["rssi"] = float(stripped.split(":", 1)[1].split()[0])
        elif stripped.startswith("last seen:") and stripped.endswith("ms ago"):
            # iw also prints "last seen: 1523.412s [boottime]"; only the age is used.
            current["age_ms"] = int(stripped.split(":", 1)[1].split()[0])
        elif stripped.startswith("SSID:") and "ssid" not in current:
            current["ssid"] = _iw_unescape(stripped[len("SSID:"):].strip())
    flush()
    return access_points


def _split_terse(line: str) -> List[str]:
    # nmcli -t separates fields with ':' and escapes ':' and '\' inside values with '\'.
    fields, field, escaped = [], "", False
    for char in line:
        if escaped:
            field += char
            escaped = False
        elif char == "\\":
            escaped = True
        elif char == ":":
            fields.append(field)
            field = ""
        else:
            field += char
    fields.append(field)
    return fields


def nm_quality_to_dbm(quality: int) -> float:
    """NetworkManager's SIGNAL is a 0..100 quality computed as 2 * (dBm + 100), clamped;
    this is its inverse (so 100 means -50 dBm or stronger)."""
    return quality / 2.0 - 100.0


def check_nmcli_errors(output: str) -> None:
    if "Scanning not allowed" in output or "Device or resource busy" in output:
        raise ScanBusy(output.strip())
    if output.startswith("Error:"):
        raise ScanFailed("nmcli: " + output.strip())


def parse_nmcli_list(output: str) -> List[AccessPoint]:
    """The lines of `nmcli -t -f BSSID,SSID,FREQ,SIGNAL dev wifi list`."""
    check_nmcli_errors(output)
    access_points = []
    for line in output.splitlines():
        if not line.strip():
            continue
        fields = _split_terse(line)
        if len(fields) != 4:
            continue
        bssid, ssid, freq, signal = fields
        bssid = bssid.lower()
        if not BSSID_RE.match(bssid):
            continue
        try:
            frequency = int(freq.split()[0])
            quality = int(signal)
        except (ValueError, IndexError):
            continue
        access_points.append(AccessPoint(bssid, ssid, frequency, nm_quality_to_dbm(quality)))
    return access_points


def valid_reading(ap: AccessPoint) -> bool:
    """What the grid mapper accepts: a well-formed BSSID and an RSSI in [-120, 0]."""
    return bool(BSSID_RE.match(ap.bssid)) and -120.0 <= ap.rssi <= 0.0
