"""Figures drawn from the derivations and the checks' results, one module per part of the paper.

Each ``*_figure`` function takes its inputs and returns a :class:`matplotlib.figure.Figure`; it never
touches the filesystem. The inputs are the :class:`~verify.paper.params.GameParameters` (plus an ``extent``
or a few drawing options) and, where a figure draws data a check computed, one small frozen dataclass
defined beside it that names that data and states its shapes (:class:`PhaseDiagram`, :class:`OcpTrajectories`,
:class:`Theorem1Plays`, :class:`OmegaMaps`, :class:`CycleDrawing`, :class:`RobustnessCurves`,
:class:`HjiFields`, :class:`AxisBounds`, :class:`AtlasMap`). The caller saves the figure under a name of its
choosing, in a check with ``ctx.save_figure(fig, name)`` (:meth:`verify.core.Context.save_figure`), the one place
that writes ``name.pdf`` (for the report) and ``name.png`` and closes the figure. Nothing here re-derives a formula:
the curves are the SymPy results of :mod:`derivations`, lambdified.

* :mod:`.style`: the Agg backend, the text width, the fonts, shared labels and legends (imported first);
* :mod:`.section4`, :mod:`.section5`, :mod:`.section6`, :mod:`.appendix`: the paper's figures by section;
* :mod:`.value`: beyond the paper (the HJI value and the value's bounds); :mod:`.atlas`: the claim atlas map.

Every public name is importable from here.
"""
from verify.paper.figures import style  # noqa: F401  (first: the Agg backend before any pyplot figure)
from verify.paper.figures.section4 import OcpTrajectories, singular_surfaces_figure, partition_figure, two_partitions_figure, regions_figure, value_function_figure, ocp_trajectories_figure
from verify.paper.figures.section5 import Theorem1Plays, OmegaMaps, CycleDrawing, theorem1_figure, omega_map_figure, lemma2_cycle_figure
from verify.paper.figures.section6 import RobustnessCurves, radial_map_figure, fig10_roots_figure, fig8_mirror_projection_figure, image_partition_figure, image_robustness_figure
from verify.paper.figures.appendix import PhaseDiagram, phase_diagram_figure
from verify.paper.figures.value import (HjiFields, AxisBounds, PlayersTable, hji_gap_figure, hji_controls_figure,
                                       value_bounds_axis_figure, players_table_figure)
from verify.paper.figures.atlas import AtlasMap, atlas_map_figure

__all__ = ["PhaseDiagram", "OcpTrajectories", "Theorem1Plays", "OmegaMaps", "CycleDrawing", "RobustnessCurves",
           "HjiFields", "AxisBounds", "singular_surfaces_figure", "radial_map_figure", "phase_diagram_figure", "partition_figure",
           "two_partitions_figure", "fig10_roots_figure", "regions_figure", "value_function_figure",
           "ocp_trajectories_figure", "theorem1_figure", "omega_map_figure", "lemma2_cycle_figure",
           "fig8_mirror_projection_figure", "image_partition_figure", "image_robustness_figure", "hji_gap_figure",
           "hji_controls_figure", "value_bounds_axis_figure", "PlayersTable", "players_table_figure", "AtlasMap",
           "atlas_map_figure"]
