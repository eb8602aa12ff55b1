"""Physical constants and tolerances shared by every stage, each defined once.

Units: SI (metres, kilograms, seconds, newtons).
"""

GRAVITY = 9.81  # m/s^2: the magnitude of gravity along -y in the sagittal plane
