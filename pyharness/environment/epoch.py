"""UTC epochs: ISO 8601 parsing and Julian dates.

Simulation time is seconds since an `Epoch`. Leap seconds are ignored and UT1 is taken as
UTC (|UT1 - UTC| < 0.9 s, i.e. < 0.004 deg of Earth rotation), and TT - UTC (69 s) is
ignored in the low-precision solar ephemeris (< 0.001 deg of solar longitude).
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, timedelta, timezone

import numpy as np

from pyharness.environment.constants import JD_J2000, JD_UNIX_EPOCH

_SECONDS_PER_DAY = 86_400.0


@dataclass(frozen=True)
class Epoch:
    """A UTC instant; `julian_date(t_s)` gives the Julian date `t_s` seconds later."""

    utc: datetime  # timezone-aware, UTC

    @classmethod
    def from_iso8601(cls, text: str) -> "Epoch":
        """Parse e.g. `2024-03-20T03:06:00Z` or `2024-03-20 03:06+01:00`.

        A time without an offset is taken as UTC. Raises ValueError on bad text.
        """
        stamp = datetime.fromisoformat(text.strip())
        if stamp.tzinfo is None:
            stamp = stamp.replace(tzinfo=timezone.utc)
        return cls(stamp.astimezone(timezone.utc))

    @property
    def julian_date_utc(self) -> float:
        """Julian date of the epoch itself (days)."""
        return JD_UNIX_EPOCH + self.utc.timestamp() / _SECONDS_PER_DAY

    def julian_date(self, t_s: float | np.ndarray) -> float | np.ndarray:
        """Julian date (UTC, days) of `t_s` seconds after the epoch; vectorised."""
        return self.julian_date_utc + np.asarray(t_s, dtype=float) / _SECONDS_PER_DAY

    def datetime_at(self, t_s: float) -> datetime:
        """UTC datetime `t_s` seconds after the epoch."""
        return self.utc + timedelta(seconds=float(t_s))

    def decimal_year(self, t_s: float | np.ndarray = 0.0) -> float | np.ndarray:
        """Decimal year (Julian years of 365.25 days from J2000.0)."""
        return 2000.0 + (self.julian_date(t_s) - JD_J2000) / 365.25

    def isoformat(self) -> str:
        return self.utc.isoformat().replace("+00:00", "Z")


def julian_centuries_since_j2000(julian_date: float | np.ndarray) -> float | np.ndarray:
    """Julian centuries (36525 days) from J2000.0."""
    return (np.asarray(julian_date, dtype=float) - JD_J2000) / 36_525.0
