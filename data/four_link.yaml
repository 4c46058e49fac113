# Four links of unequal lengths and masses, the centre of mass of the last off its midpoint.
name: four_link
title: A four-link planar arm with unequal links
description: >-
  A planar arm of four links of decreasing length and mass, the last one carrying a tool that
  moves its centre of mass towards the tip. At rest, its end effector must accelerate upwards and
  to the right; the arm is redundant by two.
parameters:
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
robot:
  gravity: [0, -g]
  links:
    - {length: 0.6, mass: 3}
    - {length: 0.5, mass: 2}
    - {length: 0.4, mass: 1.5}
    - {length: 0.3, mass: 1, com: 0.2, inertia: 0.012}
state:
  q: [pi/3, -pi/4, -pi/6, pi/4]
task:
  pdd: [1/2, 1/2]
costs: [joint, absolute, inertia, torque]
