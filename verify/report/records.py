"""What the report reads off a claim record: the colour key of its status.

The statuses themselves, with their meaning and colours, are declared once, by
:class:`verify.core.Status`, and the rule for a deviation once, by
:func:`verify.core.deviates`; this module only maps the words found in a
``results.json`` onto the statuses, with a fallback for words it does not know.
"""
from __future__ import annotations

from typing import Any

from verify.core import Status

__all__ = ["STATUSES", "UNKNOWN", "status_key"]

#: Every status, in the catalogue's order (strongest first).
STATUSES: tuple[Status, ...] = tuple(Status)

#: The colour key of a status word this version does not know (a newer schema's, or a typo).
UNKNOWN = "unknown"

_WORDS = frozenset(s.value for s in Status)


def status_key(status: Any) -> str:
    """The key of a status's colours (``st<key>``, ``sttext<key>`` in the template).

    Parameters
    ----------
    status : Any
        A status word from ``results.json`` (or a :class:`~verify.core.Status`).

    Returns
    -------
    str
        The status word if it names a :class:`~verify.core.Status`, else
        :data:`UNKNOWN` (also for values that are not strings).
    """
    return str(status) if isinstance(status, str) and status in _WORDS else UNKNOWN
