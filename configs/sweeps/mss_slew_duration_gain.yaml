description: MSS 180 deg out-of-plane slew (thesis §4.4) with the station's attitude held by LQR, slew duration against the attitude weight
# The slew (Eq. 4.4) disturbs the station's attitude and excites the links. An FLT would cancel that
# disturbance exactly (its F~ carries the slew terms, Eq. 5.8a), so from rest the error stays zero at
# every gain; a linear regulator does not, which is the trade-off swept here: Bryson's-rule LQR on the
# linearization about the design configuration, with the largest acceptable attitude error as the axis
# (smaller: stiffer attitude loop, more torque). The pointing error (Eq. 4.5) is taken at the end.
config: ../mss.yaml
duration_orbits: 0.15           # 900 s: the longest slew (600 s) and 300 s after it
controller:
  type: lqr
  angle_deg: 0.01               # deg, largest acceptable attitude error (Bryson's rule)
  rate_deg_s: 0.01              # deg/s, largest acceptable attitude rate
  torque: 100.0                 # N m, largest acceptable generalized torque
grid:
  plant.lower_link.slew.duration: [300.0, 450.0, 600.0]   # s (Figs. 4-22 to 4-24: 5, 7.5, 10 min)
  controller.angle_deg: [0.001, 0.01, 0.1]
metrics:
  settling: {absolute_deg: 0.001}
  pointing_at_orbits: 0.15
solver: {method: LSODA, rtol: 1.0e-8}
