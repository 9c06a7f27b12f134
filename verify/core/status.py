"""The status vocabulary: the one place that lists the statuses and everything said about each.

Paper-neutral (``verify.core``): the words, meanings, colours, the command line's marks and the order of
severity come from :class:`Status`; nothing else lists them.
"""
from __future__ import annotations

import enum

__all__ = ["Status", "Verdict"]


class Status(str, enum.Enum):
    """The statuses of ``CLAIMS.md``, plus ``skipped``, each with its meaning and its colour.

    Each member is declared once, here, with everything the toolkit says about it:
    the word written to ``results.json``, the one-line meaning (after the Statuses
    section of ``CLAIMS.md``) and the colours the report and its dependency graph
    show it in. A member compares equal to its word (``Status.REFUTED ==
    "refuted"``), and ``Status("refuted")`` looks it up.

    Attributes
    ----------
    meaning : str
        What the status says about a claim, in one line.
    colour : str
        The fill colour, as an xcolor ``HTML`` hex code (``006400``).
    text_colour : str
        The xcolor name of the text colour readable on that fill (``white`` or ``black``).
    """

    CERTIFIED = ("certified", "exact symbolic identity, or a rigorous certificate over a stated domain",
                 "006400", "white", "OK", True)  # dark green
    VERIFIED = ("verified", "numerically confirmed; the sample count, domain and tolerance are recorded in "
                "the evidence", "5CB85C", "black", "ok", True)  # green
    REFUTED = ("refuted", "a counterexample was found", "D32F2F", "white", "XX", True)  # red
    FAILED = ("failed", "the check ran but could not decide the claim", "F0960F", "black", "??", False)  # orange
    ERROR = ("error", "the check crashed; its message and traceback are recorded and the run goes on",
             "9C27B0", "white", "!!", False)  # purple
    SKIPPED = ("skipped", "not implemented yet, or the claim's hypotheses fail for these parameters",
               "C8C8C8", "black", "--", False)  # grey

    def __new__(cls, value: str, meaning: str, colour: str, text_colour: str, mark: str, decided: bool) -> "Status":
        """Create a member whose value is ``value`` and which carries its meaning, colours, mark and decidedness."""
        obj = str.__new__(cls, value)
        obj._value_ = value
        obj._meaning, obj._colour, obj._text_colour = meaning, colour, text_colour
        obj._mark, obj._decided = mark, decided
        return obj

    @property
    def mark(self) -> str:
        """The two-character mark of the command line's table (``OK``, ``ok``, ``XX``, ``??``, ``!!``, ``--``)."""
        return self._mark

    @property
    def decided(self) -> bool:
        """Whether the status decides its claim (``certified``, ``verified`` or ``refuted``)."""
        return self._decided

    @property
    def meaning(self) -> str:
        """What the status says about a claim, in one line (``CLAIMS.md``, Statuses)."""
        return self._meaning

    @property
    def colour(self) -> str:
        """The fill colour of the status in the report and the graph, an xcolor ``HTML`` hex code."""
        return self._colour

    @property
    def text_colour(self) -> str:
        """The xcolor name of the text colour on :attr:`colour` (``white`` or ``black``)."""
        return self._text_colour

    def __str__(self) -> str:  # so f-strings and JSON show the plain word
        return self.value


class Verdict(str, enum.Enum):
    """The verdicts of a certificate or witness record (:func:`verify.prover.record.certificate_record`), each with
    the method status it supports: a proof is ``proven`` (``certified``), a rigorous counterexample ``refuted``, and
    anything else ``undecided`` (``failed``)."""

    PROVEN = ("proven", Status.CERTIFIED)
    REFUTED = ("refuted", Status.REFUTED)
    UNDECIDED = ("undecided", Status.FAILED)

    def __new__(cls, value: str, status: Status) -> "Verdict":
        """Create a member whose value is ``value`` and which carries the method status it supports."""
        obj = str.__new__(cls, value)
        obj._value_ = value
        obj._status = status
        return obj

    @property
    def status(self) -> Status:
        """The method status the verdict supports."""
        return self._status

    def __str__(self) -> str:
        return self.value

