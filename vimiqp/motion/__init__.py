"""Motion stage (paper Sec. IV-B): sampled object motions between roadmap regions.

``sampling`` builds the knots of one motion (straight moves with turns, supported pivots)
and checks them against the world; ``proposals`` decides which motion each try of a
roadmap edge is.
"""
