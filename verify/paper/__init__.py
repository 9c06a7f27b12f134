"""Everything about the paper *Image Feedback based Optimal Control and the Value of Information in a Differential
Game*: its parameters, the game (surfaces, partition, synthesis, strategies, the closed loop, HJI), the camera, the
paper's certificates, the optimal-control problems, the figures, the claims (one unit each, ordered by the
catalogue), and the atlas, bench and fault-catalogue specifics.

It stands on two paper-neutral floors, :mod:`verify.core` and :mod:`verify.prover`, and on the SymPy
derivations of :mod:`derivations`.
"""
