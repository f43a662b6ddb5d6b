name: insat2_fe
description: INSAT II with its solar array from a finite-element grid (configs/fe/make_modal.py), geosynchronous

# As configs/insat2.yaml, but the solar array is kind: modal, its four lowest modes from an 18 x 6
# cell grillage of Euler-Bernoulli beams (60 kg, 9 m x 3.162 m, D from the 0.29 Hz beam-like mode,
# nu = 0), written by `python3 configs/fe/make_modal.py` into configs/fe/insat2_array.npz.
#
# Geometry (§5.2, §5.4). A 1.7 m x 1.8 m x 1.9 m main body, a solar array "extending to 9 m" and a
# 15 m solar boom "attached on the opposite end" to balance the solar pressure torque. Both lie
# along the pitch axis (orbit normal): the pitch inertia is "considerably smaller than that for
# the roll or yaw" (§5.2), the array and the boom bend along the local horizontal (epsilon_1^x,
# delta_2^z) and the boom also along the local vertical (delta_2^y, "about the roll axis"), §5.4.
# The equilibrium is the design configuration (§5.2).
#
# Known mismatch: with uniform appendages of Table 5-1's masses and lengths the rigid composite
# inertia about the system cm is diag(768, 4454, 4354) kg m^2. Table 5-2's rigid-case torques
# (Q = M v at t = 0, v = K_p x 1 deg in orbit-rate units) imply about (660, 2550, 2490), close to
# the sum of Table 5-1's body inertias (770, 2467, 2367): the thesis evidently used the tabulated
# appendage inertias, which no uniform 60 kg, 9 m plate or 5 kg, 15 m beam has (see below).

orbit:
  period: 86164.1           # s: geosynchronous (one sidereal day), §5.2
  eccentricity: 0.0         # circular
  true_anomaly_start: 0.0   # deg
  ascending_node: 0.0       # deg
  inclination: 0.0          # deg
  perigee_argument: 0.0     # deg
  frozen: false

initial:                    # Figs. 5-2a, 5-6 to 5-8: psi_0 = phi_0 = lambda_0 = 1 deg. (Fig. 5-2b instead
  pitch: 1.0                # starts from psi'_0 = phi'_0 = lambda'_0 = 1, i.e. rates of n = 7.2921e-5 rad/s
  roll: 1.0                 # = 4.1781e-3 deg/s each, with zero angles.)
  yaw: 1.0

bodies:
  - name: main_body         # B_c
    kind: rigid
    mass: 1035.0            # kg, m_c (Table 5-1)
    # (I_xx, I_yy, I_zz)_c = (718, 1960, 1810) kg m^2 (Table 5-1), about pitch, yaw and roll
    inertia: [[718.0, 0.0, 0.0], [0.0, 1960.0, 0.0], [0.0, 0.0, 1810.0]]

  - name: solar_array       # B_1, the cantilever plate as an FE grid: 0.2896 Hz (beam-like), 1.81 Hz
    kind: modal             # (first torsion-like), 1.88 Hz (second bending); the file's fourth, 5.05 Hz, is left out
    parent: main_body
    attach: [0.85, 0.0, 0.0]       # m: centre of the +X face; the grid's root node 0 is there
    orientation: [0.0, 0.0, 0.0]   # own X = +X_c, width along Y_c, deflects along Z_c
    file: fe/insat2_array.npz
    modes: 3
    damping: 0.0
    output_nodes: [129, 126, 132]  # the tip's centre and its two corners (x = 9 m, y = 0, -w/2, +w/2)

  - name: solar_boom        # B_2, cantilever beam
    kind: beam
    parent: main_body
    attach: [-0.85, 0.0, 0.0]      # m: centre of the -X face, opposite the array (§5.2)
    orientation: [0.0, 180.0, 0.0] # own X = -X_c (away from the body), own Y = +Y_c (P: local
                                   # vertical, delta_2^y), own Z = -Z_c (Q: local horizontal, delta_2^z)
    mass: 5.0               # kg, m_2 (Table 5-1)
    length: 15.0            # m, l_2 (§5.2, Table 5-1)
    # Table 5-1's (I_yy)_2 = (I_zz)_2 = 300 kg m^2 is below a uniform 5 kg, 15 m beam's m l^2/3 = 375
    # (about its root), and (I_xx)_2 = 2 suggests a tip sail; a uniform beam keeps m and l.
    frequency: 0.32         # Hz, omega_2^1 (Table 5-1)
    modes: 1
