"""Exact SymPy derivations of the paper's formulas.

Each module derives one family of formulas from first principles and returns SymPy
expressions (cached): :mod:`.model` (Eqs. (1)-(2)), :mod:`.hamiltonian` (Isaacs'
main equation, Eq. (8), the adjoint), :mod:`.paths` (the usable part, Eq. (A.1)/(11),
Lemmas 5-9, Eq. (9), the barrier and Eq. (A.3)), :mod:`.quartic` (Lemma 10, Eq. (A.2)),
:mod:`.camera` (Section 6) and :mod:`.viscosity` (Isaacs' equation at the universal surface, viscosity sense). :mod:`.printed` holds the formulas exactly as the
paper prints them and :mod:`.compare` compares the two.
"""
