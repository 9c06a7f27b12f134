"""What a check may use: the run context (parameters, depth, figure directory, seed, workers).

Paper-neutral (``verify.core``): the parameters are whatever object the paper's catalogue defines (they are
handed to its checks and hypotheses untouched; the runner needs only their ``to_dict()``).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from verify.core.io import save_figure
from verify.core.records import Outcome, RecordError, is_figure_entry

__all__ = ["Context", "Check"]


@dataclass(frozen=True)
class Context:
    """What a check may use: the parameters, the run's depth, where figures go, and a seed.

    The depth is ``quick`` (small samples), the default, or ``thorough`` (larger samples);
    at most one of the two flags is set. Checks choose by depth only through :meth:`samples`
    (counts) and :meth:`pick` (any value), never by testing the flags themselves, so every
    choice has its three values in one place. ``variants`` lets a check add parameter sets of its own to the given
    one (``partition-ocp`` and ``value-hji`` check two more by default); the claim atlas turns it off, so that a
    cell's verdict is about the cell's parameters alone.
    """

    params: Any
    quick: bool = False
    figure_dir: Path | None = Path("reports/figures")   # None: the run draws no figures (a sweep, a test's edge run)
    seed: int = 20261212
    jobs: int = 2          # worker processes a check may use inside itself (the run's --jobs)
    thorough: bool = False
    variants: bool = True  # checks may add parameter sets of their own (False: the given point only, as in the atlas)

    def __post_init__(self) -> None:
        if self.quick and self.thorough:
            raise ValueError("a run is either quick or thorough, not both")

    @property
    def depth(self) -> str:
        """``"quick"``, ``"default"`` or ``"thorough"``."""
        return "quick" if self.quick else "thorough" if self.thorough else "default"

    def save_figure(self, fig: Any, name: str, caption: str) -> dict[str, str] | None:
        """Write ``fig`` as ``name.pdf`` and ``name.png`` into :attr:`figure_dir`, close it, and return the
        record's figure entry ``{"file": "name.pdf", "caption": caption}`` (for ``Outcome.figures``).

        A paper's figure functions only draw; a check saves what they return here,
        under the name the report refers to. ``caption`` says what the figure shows, in plain text (the
        report typesets ``$...$`` as math); a file name is not a caption. In a run without figures
        (``figure_dir`` is ``None``) the figure is closed unwritten and the entry is ``None``, which the
        runner leaves out of the record. ``fig`` may be a function of no argument that draws it: it is then
        called only in a run with figures (drawing one can cost a check's whole time, as in the atlas's cells).
        """
        if not is_figure_entry({"file": f"{name}.pdf", "caption": caption}):   # with figures or without
            raise RecordError(f"figure {name!r}: the caption must say what the figure shows (got {caption!r})")
        if self.figure_dir is None:   # a run without figures: the verdict never depends on one
            if not callable(fig):
                import matplotlib.pyplot as plt   # lazily, as in verify.core.io.save_figure
                plt.close(fig)
            return None
        return {"file": save_figure(fig() if callable(fig) else fig, self.figure_dir, name), "caption": caption}

    def samples(self, full: int, quick: int, thorough: int | None = None) -> int:
        """The sample count for this run depth; ``thorough`` defaults to ``full``."""
        return self.pick(full, quick=quick, thorough=thorough)

    def pick(self, default: Any, *, quick: Any = None, thorough: Any = None) -> Any:
        """Any value chosen by run depth (grid sizes, lists of levels, flags): the one mechanism checks use.

        Parameters
        ----------
        default : object
            The value at the default depth.
        quick, thorough : object, optional
            The values under ``--quick`` and ``--thorough``; each falls back to ``default`` when ``None``.

        Returns
        -------
        object
            ``quick`` in a quick run, ``thorough`` in a thorough one, else ``default`` (``None`` falls back).
        """
        if self.quick and quick is not None:
            return quick
        if self.thorough and thorough is not None:
            return thorough
        return default


Check = Callable[[Context], Outcome]
