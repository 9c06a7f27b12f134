"""The claim dependency graph, laid out in Python and drawn as TikZ code.

The layout is a small Sugiyama-style pipeline:

1. *layering* by longest path from the roots, so every dependency sits in a
   strictly earlier layer than the claims that use it;
2. *dummy nodes* on edges that span more than one layer, so long edges are
   routed between the boxes instead of through them;
3. *crossing reduction* by alternating down/up barycentre sweeps, each followed
   by adjacent exchanges that remove crossings, keeping the ordering with the
   fewest crossings;
4. *coordinates* by pulling each node towards the mean position of its
   neighbours while keeping the boxes of a layer apart.

Layers run from top (the roots) to bottom; arrows point from a dependency to
the claim that depends on it.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Hashable, Iterable, Mapping

from verify.core.results import ClaimResult, typed_claims
from verify.report.escape import claim_label, latex_escape
from verify.report.findings import rests_on_refuted
from verify.report.records import status_key

__all__ = ["GraphLayout", "layout_graph", "dependency_graph_tikz", "graph_parts", "graph_width"]

# Geometry in centimetres (TikZ's default unit).
_LAYER_GAP = 1.25      # vertical distance between layers
_CHAR_WIDTH = 0.13     # estimated width of one \scriptsize sans-serif character
_BOX_PADDING = 0.35    # inner sep on both sides plus the rounded border
_NODE_GAP = 0.35       # minimum white space between two boxes of a layer (a part of the graph fits a portrait page at 6 pt)
_DUMMY_WIDTH = 0.15    # room an edge passing through a layer needs
_SWEEPS = 12           # barycentre sweeps (alternating down and up)
_PLACEMENT_ROUNDS = 6  # coordinate relaxation rounds


@dataclass(frozen=True)
class GraphLayout:
    """A layered drawing of the dependency graph.

    Attributes
    ----------
    layers : tuple of tuple of str
        The claim ids of each layer, in drawing order (left to right); layer 0
        holds the claims without dependencies.
    layer_of : Mapping[str, int]
        The layer of each claim id.
    edges : tuple of (str, str)
        ``(dependency, dependent)`` pairs, one per declared dependency whose
        both ends are in the graph.
    x : Mapping[str, float]
        Horizontal position of each claim's box centre, in cm.
    routes : Mapping[(str, str), tuple of (float, float)]
        For each edge, the intermediate points (x, y) in cm through which it
        passes the layers it spans; empty for edges between adjacent layers.
    crossings : int
        The number of edge crossings of the chosen ordering (counted on the
        segments between adjacent layers).
    """

    layers: tuple[tuple[str, ...], ...]
    layer_of: Mapping[str, int]
    edges: tuple[tuple[str, str], ...]
    x: Mapping[str, float]
    routes: Mapping[tuple[str, str], tuple[tuple[float, float], ...]]
    crossings: int

    def y(self, claim_id: str) -> float:
        """Vertical position (cm) of a claim's layer; layer 0 is at the top.

        Parameters
        ----------
        claim_id : str
            A claim id of the graph.

        Returns
        -------
        float
            ``-layer * gap``, so that later layers are drawn lower.
        """
        return -self.layer_of[claim_id] * _LAYER_GAP


def _edges(claims: Mapping[str, ClaimResult]) -> list[tuple[str, str]]:
    """The ``(dependency, dependent)`` pairs among the given claims.

    Dependencies on ids outside ``claims`` (a run restricted with ``--only``)
    are dropped: there is no node to draw them from.
    """
    edges = []
    for cid, rec in claims.items():
        fixes = rec.corrects
        if fixes in claims and fixes not in rec.depends:
            edges.append((fixes, cid))   # drawn dotted: a corrected statement sits below the claim it corrects
        for dep in dict.fromkeys(rec.depends):
            if dep == cid:
                raise ValueError(f"dependency cycle: claim {cid!r} depends on itself")
            if dep in claims:
                edges.append((dep, cid))
    return edges


def _longest_path_layers(ids: list[str], edges: list[tuple[str, str]]) -> dict[str, int]:
    """Layer of each node = length of the longest dependency chain below it (Kahn's order)."""
    preds: dict[str, list[str]] = {v: [] for v in ids}
    succs: dict[str, list[str]] = {v: [] for v in ids}
    for u, v in edges:
        preds[v].append(u)
        succs[u].append(v)
    missing = {v: len(preds[v]) for v in ids}
    ready = [v for v in ids if missing[v] == 0]
    layer: dict[str, int] = {}
    while ready:
        v = ready.pop(0)
        layer[v] = 1 + max((layer[p] for p in preds[v]), default=-1)
        for w in succs[v]:
            missing[w] -= 1
            if missing[w] == 0:
                ready.append(w)
    if len(layer) < len(ids):
        stuck = [v for v in ids if v not in layer]
        raise ValueError(f"dependency cycle among claims: {', '.join(stuck)}")
    return layer


def _crossings(order: list[list[Hashable]], down: dict[Hashable, list[Hashable]]) -> int:
    """Edge crossings between adjacent layers (pairs of segments whose ends are inverted)."""
    total = 0
    for upper, lower in zip(order, order[1:]):
        pos_l = {n: i for i, n in enumerate(lower)}
        segs = [(i, pos_l[m]) for i, n in enumerate(upper) for m in down[n]]
        for i, (a1, b1) in enumerate(segs):
            for a2, b2 in segs[i + 1:]:
                if (a1 - a2) * (b1 - b2) < 0:
                    total += 1
    return total


def _width(node: Hashable) -> float:
    """Estimated width (cm) of a node: a box for a claim id, a thin slot for a dummy."""
    return _BOX_PADDING + _CHAR_WIDTH * len(node) if isinstance(node, str) else _DUMMY_WIDTH


def _place(desired: list[float], gaps: list[float]) -> list[float]:
    """Positions as close to ``desired`` as a left and a right pass allow, keeping ``gaps``.

    Both passes keep consecutive positions at least ``gaps[i]`` apart, and so
    does their average, which removes the one-sided drift of either pass.
    """
    n = len(desired)
    left = list(desired)
    for i in range(1, n):
        left[i] = max(desired[i], left[i - 1] + gaps[i - 1])
    right = list(desired)
    for i in range(n - 2, -1, -1):
        right[i] = min(desired[i], right[i + 1] - gaps[i])
    return [(a + b) / 2 for a, b in zip(left, right)]


def layout_graph(claims: Mapping[str, ClaimResult | Mapping[str, Any]], sink: Iterable[str] = ()) -> GraphLayout:
    """Lay the claim dependency graph out in layers.

    Parameters
    ----------
    claims : Mapping[str, ClaimResult]
        ``results.claims`` (JSON forms are read partially): each record's ``depends`` names the claims
        it uses. Dependencies on ids that are not keys are ignored.
    sink : iterable of str, optional
        Claims without dependencies drawn just above their first user instead of in the top layer (the ghosts of a
        part, :func:`dependency_graph_tikz`, which would otherwise all crowd the top layer).

    Returns
    -------
    GraphLayout
        Layers (longest path from the roots), the order within each layer
        after barycentre crossing reduction, and coordinates.

    Raises
    ------
    ValueError
        If the dependencies contain a cycle.
    """
    claims = typed_claims(claims)
    ids = list(claims)
    edges = _edges(claims)
    layer_of = _longest_path_layers(ids, edges)
    for cid in sink:
        users = [layer_of[v] for u, v in edges if u == cid]
        if users and not any(v == cid for _, v in edges):
            layer_of[cid] = min(users) - 1
    n_layers = 1 + max(layer_of.values(), default=-1)

    # Split long edges into unit segments through dummy nodes (tuples, so they never clash with ids).
    chains: dict[tuple[str, str], list[Hashable]] = {}
    node_layer: dict[Hashable, int] = dict(layer_of)
    for u, v in edges:
        chain: list[Hashable] = [u]
        for k in range(layer_of[u] + 1, layer_of[v]):
            dummy = ("dummy", u, v, k)
            node_layer[dummy] = k
            chain.append(dummy)
        chain.append(v)
        chains[(u, v)] = chain
    up: dict[Hashable, list[Hashable]] = {n: [] for n in node_layer}
    down: dict[Hashable, list[Hashable]] = {n: [] for n in node_layer}
    for chain in chains.values():
        for a, b in zip(chain, chain[1:]):
            down[a].append(b)
            up[b].append(a)

    order: list[list[Hashable]] = [[] for _ in range(n_layers)]
    for n in node_layer:  # claims in catalogue order first, then dummies
        order[node_layer[n]].append(n)

    def sweep(downward: bool) -> None:
        """Reorder each layer by the mean position of its neighbours in the previous layer swept."""
        layers = range(1, n_layers) if downward else range(n_layers - 2, -1, -1)
        for li in layers:
            ref = order[li - 1] if downward else order[li + 1]
            ref_pos = {n: i for i, n in enumerate(ref)}
            own_pos = {n: i for i, n in enumerate(order[li])}
            nbrs = up if downward else down

            def bary(n: Hashable) -> float:
                ns = nbrs[n]
                # A node without neighbours on that side keeps its place (scaled to the reference layer).
                if not ns:
                    return own_pos[n] * max(len(ref), 1) / max(len(order[li]), 1)
                return sum(ref_pos[m] for m in ns) / len(ns)

            order[li].sort(key=bary)  # stable: ties keep their previous order

    def transpose() -> None:
        """Swap neighbours in a layer while that removes crossings with the adjacent layers."""
        improved = True
        while improved:
            improved = False
            for li, layer in enumerate(order):
                above = {n: i for i, n in enumerate(order[li - 1])} if li > 0 else {}
                below = {n: i for i, n in enumerate(order[li + 1])} if li + 1 < n_layers else {}

                def cost(a: Hashable, b: Hashable) -> int:
                    # Crossings among the edges of a and b when a is left of b.
                    return (sum(above[p] > above[q] for p in up[a] for q in up[b])
                            + sum(below[p] > below[q] for p in down[a] for q in down[b]))

                for j in range(len(layer) - 1):
                    a, b = layer[j], layer[j + 1]
                    if cost(b, a) < cost(a, b):
                        layer[j], layer[j + 1] = b, a
                        improved = True

    best = [list(layer) for layer in order]
    best_crossings = _crossings(order, down)
    for i in range(_SWEEPS):
        sweep(downward=i % 2 == 0)
        transpose()
        c = _crossings(order, down)
        if c < best_crossings:
            best, best_crossings = [list(layer) for layer in order], c
    order = best

    # Coordinates: start packed and centred, then relax towards neighbours' mean.
    x: dict[Hashable, float] = {}
    gaps = [[(_width(a) + _width(b)) / 2 + _NODE_GAP for a, b in zip(layer, layer[1:])] for layer in order]
    for layer, g in zip(order, gaps):
        pos = [0.0]
        for gap in g:
            pos.append(pos[-1] + gap)
        shift = pos[-1] / 2 if pos else 0.0
        x.update({n: p - shift for n, p in zip(layer, pos)})
    for i in range(_PLACEMENT_ROUNDS):
        layers = range(n_layers) if i % 2 == 0 else range(n_layers - 1, -1, -1)
        for li in layers:
            layer = order[li]
            desired = []
            for n in layer:
                ns = up[n] + down[n]
                desired.append(sum(x[m] for m in ns) / len(ns) if ns else x[n])
            x.update(zip(layer, _place(desired, gaps[li])))

    routes = {
        edge: tuple((round(x[d], 3), -node_layer[d] * _LAYER_GAP) for d in chain[1:-1])
        for edge, chain in chains.items()
    }
    return GraphLayout(
        layers=tuple(tuple(n for n in layer if isinstance(n, str)) for layer in order),
        layer_of=layer_of,
        edges=tuple(edges),
        x={n: round(x[n], 3) for n in ids},
        routes=routes,
        crossings=best_crossings,
    )


def _part_claims(claims: Mapping[str, ClaimResult], part: Iterable[str]) -> tuple[dict[str, ClaimResult], set[str]]:
    """The claims of one part of the graph and its *ghosts*: the direct dependencies (and corrected claims) of the
    part that lie outside it, drawn without dependencies of their own so that the part's arrows have a tail."""
    keep = set(part)
    ids = [cid for cid in claims if cid in keep]
    outside = {dep for cid in ids for dep in (*claims[cid].depends, claims[cid].corrects or "")
               if dep in claims and dep not in ids}
    drawn = {cid: (claims[cid] if cid in ids else replace(claims[cid], depends=(), corrects=None))
             for cid in claims if cid in ids or cid in outside}
    return drawn, outside


def graph_parts(claims: Mapping[str, ClaimResult | Mapping[str, Any]], max_nodes: int = 18) -> list[tuple[str, ...]]:
    """Split the claims into parts of whole sections for a graph each (so each fits a portrait page at its type size).

    A corrected statement goes with the claim it corrects. The other claims go by section, the sections in the order
    of their dependencies (a section before those that use it; the report's order among the rest), packed greedily:
    a part is closed when the next section would take it beyond ``max_nodes`` claims (a larger section is a part of
    its own).

    Parameters
    ----------
    claims : Mapping[str, ClaimResult]
        ``results.claims``, in the report's order.
    max_nodes : int, optional
        The most claims of a part before the corrected statements join it (its ghosts, the dependencies outside
        it, are not counted).

    Returns
    -------
    list of tuple of str
        The claim ids of each part, in the report's order; together every claim exactly once.
    """
    claims = typed_claims(claims)
    corrected = {cid: rec.corrects for cid, rec in claims.items() if rec.corrects in claims}
    sections: dict[str, list[str]] = {}
    for cid, rec in claims.items():
        if cid not in corrected:
            sections.setdefault(rec.section, []).append(cid)
    section_of = {cid: sec for sec, ids in sections.items() for cid in ids}
    uses = {sec: {section_of[d] for cid in ids for d in claims[cid].depends if d in section_of} - {sec}
            for sec, ids in sections.items()}
    order: list[str] = []
    while len(order) < len(sections):
        rest = [sec for sec in sections if sec not in order]
        ready = [sec for sec in rest if uses[sec] <= set(order)]
        order.append((ready or rest)[0])   # a cycle between sections: the report's order
    parts: list[list[str]] = []
    for sec in order:
        if parts and len(parts[-1]) + len(sections[sec]) <= max_nodes:
            parts[-1].extend(sections[sec])
        else:
            parts.append(list(sections[sec]))
    part_of = {cid: k for k, ids in enumerate(parts) for cid in ids}
    for cid, parent in corrected.items():
        while parent in corrected:
            parent = corrected[parent]
        part_of[cid] = part_of[parent]
    return [tuple(cid for cid in claims if part_of[cid] == k) for k in range(len(parts))]


def graph_width(claims: Mapping[str, ClaimResult | Mapping[str, Any]], part: Iterable[str] | None = None) -> float:
    """The natural width (cm) of a drawn graph or part: from the leftmost to the rightmost box edge."""
    claims = typed_claims(claims)
    claims, ghosts = _part_claims(claims, part) if part is not None else (claims, set())
    layout = layout_graph(claims, sink=ghosts)
    if not layout.x:
        return 0.0
    return (max(layout.x[c] + _width(c) / 2 for c in layout.x) - min(layout.x[c] - _width(c) / 2 for c in layout.x))


def dependency_graph_tikz(claims: Mapping[str, ClaimResult | Mapping[str, Any]], part: Iterable[str] | None = None) -> str:
    """Draw the claim dependency graph, or one part of it, as a ``tikzpicture``.

    Parameters
    ----------
    claims : Mapping[str, ClaimResult]
        ``results.claims`` (id -> record with ``status``, ``expected`` and
        ``depends``; JSON forms are read partially), in any order.
    part : iterable of str, optional
        Draw only these claims (:func:`graph_parts`), with their direct dependencies outside the part as *ghosts*:
        dashed white boxes, linked to their claims like the others, without arrows of their own.

    Returns
    -------
    str
        A complete ``\\begin{tikzpicture} ... \\end{tikzpicture}``. Each claim
        is a rounded box with its id, filled with the colour ``st<status>``
        and lettered in ``sttext<status>`` (both defined by the report
        template; unknown statuses use ``stunknown``), linked to the label
        ``claim:<id>``; a claim whose status deviates from its expectation
        gets a thick red dashed border; a claim that rests (transitively) on a
        refuted claim gets a red double border. Arrows run from a dependency to its
        dependent (red from a refuted claim); a dotted arrow runs from a claim to its
        corrected statement. Needs ``\\usetikzlibrary{arrows.meta}`` and hyperref.

    Raises
    ------
    ValueError
        If the dependencies contain a cycle.
    """
    claims = typed_claims(claims)
    full = claims
    ghosts: set[str] = set()
    if part is not None:
        claims, ghosts = _part_claims(claims, part)
    layout = layout_graph(claims, sink=ghosts)
    name = {cid: f"n{i}" for i, cid in enumerate(claims)}
    lines = [
        r"\begin{tikzpicture}[",
        r"  claim/.style={draw=black!70, rounded corners=2pt, inner sep=2.5pt, minimum height=4.5mm,",
        r"                font=\scriptsize\sffamily, line width=0.4pt},",
        r"  deviates/.style={draw=red!80!black, line width=1.2pt, dash pattern=on 2pt off 1pt},",
        r"  rests/.style={double=strefuted, double distance=0.9pt, draw=white, line width=0.5pt},",
        r"  fromrefuted/.style={draw=strefuted!85!black, line width=0.7pt},",
        r"  corrects/.style={densely dotted, draw=black!80, line width=0.8pt},",
        r"  ghost/.style={draw=black!60, dashed, fill=white, text=black!70},",
        r"  dep/.style={-{Stealth[length=1.6mm, width=1.2mm]}, draw=black!55, line width=0.45pt,",
        r"              rounded corners=4pt},",
        r"]",
    ]
    rests = rests_on_refuted(full)
    for cid, rec in claims.items():
        key = status_key(str(rec.status))
        if cid in ghosts:
            # drawn in its own part; here only the tail of the arrows that leave it
            style, colour = "claim, ghost", "black!70"
        else:
            style = (f"claim, fill=st{key}, text=sttext{key}" + (", rests" if rests[cid] else "")
                     + (", deviates" if rec.deviates() else ""))
            colour = f"sttext{key}"
        # An explicit colour inside the link: hyperref's link colour would be unreadable on dark fills.
        text = rf"\hyperref[{claim_label(cid)}]{{\textcolor{{{colour}}}{{{latex_escape(cid)}}}}}"
        lines.append(rf"\node[{style}] ({name[cid]}) at ({layout.x[cid]:.3f},{layout.y(cid):.3f}) {{{text}}};")
    for u, v in layout.edges:
        via = "".join(f" -- ({px:.3f},{py:.3f})" for px, py in layout.routes[(u, v)])
        style = ("dep, corrects" if claims[v].corrects == u
                 else "dep, fromrefuted" if claims[u].status == "refuted" else "dep")
        lines.append(rf"\draw[{style}] ({name[u]}){via} -- ({name[v]});")
    lines.append(r"\end{tikzpicture}")
    return "\n".join(lines) + "\n"
