name: environment_tree
description: test - the general tree with surfaces on every kind of body, solar pressure and drag on
orbit: {period: 5600, eccentricity: 0.01, true_anomaly_start: 17, ascending_node: 30, inclination: 20, perigee_argument: 40}
initial: {pitch: 0.5, roll: 3, yaw: -2}
environment: {solar_pressure: true, drag: true, co_rotation: true}
bodies:
  - name: hub
    kind: rigid
    mass: 1000
    inertia: [[900, 12, -7], [12, 700, 5], [-7, 5, 500]]
    cm: [0.1, -0.2, 0.05]
    surface:
      absorbed: 0.3
      specular: 0.5
      diffuse: 0.2
      drag_coefficient: 2.1
      facets:
        - {area: 4.0, normal: [1, 0, 0], position: [1.0, 0.2, -0.1]}
        - {area: 4.0, normal: [-1, 0, 0], position: [-1.0, 0.1, 0.0]}
        - {area: 3.0, normal: [0, 0.6, 0.8], position: [0.0, 0.9, 1.2]}
        - {area: 2.5, normal: [0, -1, 0], position: [0.3, -1.0, 0.0]}
  - name: boom
    kind: beam
    parent: hub
    mass: 20
    length: 30
    frequency: 0.2
    modes: 2
    attach: [0.5, 1.0, -0.3]
    orientation: [5, 10, 80]
    damping: 0.01
    surface: {absorbed: 0.6, specular: 0.1, diffuse: 0.3, drag_coefficient: 1.9, diameter: 0.4}
  - name: panel
    kind: plate
    parent: boom
    mass: 15
    length: 8
    width: 3
    frequency: 0.3
    modes: [2, 2]
    attach: [20, 0, 0]
    orientation: [15, -10, 25]
    surface: {absorbed: 0.2, specular: 0.7, diffuse: 0.1, drag_coefficient: 2.3}
  - {name: tipmass, kind: point_mass, parent: boom, mass: 5, attach: [30, 0, 0]}
