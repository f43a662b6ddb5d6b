description: INSAT II under the quasi-closed-loop FLT (thesis §5.4), position gain against the solar array stiffness
# The FLT makes the attitude error the critically damped e0 (1 + w t) exp(-w t), w = sqrt(kp), whatever
# the array (Eq. 5.9a); the price is torque and array deflection. Thesis gains (§5.2): 36, 64, 100 x 10^4
# in orbit-rate units; the array's 0.29 Hz (Table 5-1) is bracketed by a softer and a stiffer one.
config: ../insat2.yaml
duration_orbits: 0.002          # 172 s: about 7.5 time constants 1/w at the lowest gain
controller:
  type: flt
  kp_bar: 36.0e+4
  kv_bar: critical              # 2 sqrt(kp_bar), Eq. 5.5
grid:
  controller.kp_bar: [36.0e+4, 64.0e+4, 100.0e+4]
  plant.solar_array.frequency: [0.1, 0.29, 1.0]   # Hz
metrics:
  settling: {relative: 0.02}    # 2 % of the initial 1 deg error
solver: {method: LSODA, rtol: 1.0e-8}
