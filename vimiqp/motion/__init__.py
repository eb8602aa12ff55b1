"""Motion stage (paper Sec. IV-B): sampled object motions between roadmap regions.

``sampling`` builds the knots of one motion (straight moves with turns, supported pivots)
and checks them against the world; ``edge`` is one roadmap edge as the motion level sees
it; ``proposals`` decides which motion each try of an edge is, and ``try_order`` reorders
the deterministic tries once their motions are made.
"""
