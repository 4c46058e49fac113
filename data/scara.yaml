# A SCARA (RRP): two revolute joints about vertical axes and a vertical slide, a standard DH
# table in symbols. Not redundant: the slide sets the height, the two arms the plane.
name: scara
title: A SCARA arm (RRP)
description: >-
  Two links turn about vertical axes, the third joint slides the quill up and down. The tool point
  at the foot of the quill must accelerate sideways and downwards while the arm moves. Gravity acts
  along the slide alone: the revolute joints carry none of it.
parameters:
  l1: {value: 0.45, unit: m, description: length of link 1}
  l2: {value: 0.35, unit: m, description: length of link 2}
  l3: {value: 0.3, unit: m, description: length of the quill}
  m1: {value: 4, unit: kg, description: mass of link 1}
  m2: {value: 2.5, unit: kg, description: mass of link 2}
  m3: {value: 1, unit: kg, description: mass of the quill}
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
robot:
  dh: standard
  gravity: [0, 0, -g]
  joints:
    - {type: revolute, a: l1, mass: m1, com: [-l1/2, 0, 0], inertia: {rod: l1}}
    - {type: revolute, a: l2, alpha: pi, mass: m2, com: [-l2/2, 0, 0], inertia: {rod: l2}}
    - {type: prismatic, mass: m3, com: [0, 0, -l3/2], inertia: {rod: l3, axis: z}}
state:
  q: [pi/3, pi/2, 1/10]
  qd: [1, -1/2, 1/5]
task:
  pdd: [0, 1/2, -1]
editions:
  zh:
    title: SCARA 机械臂（RRP）
    description: >-
      两根连杆绕竖直轴转动，第三个关节使立柱上下移动。机械臂运动中，立柱下端的工具点需向侧方、向下加速。
      重力只沿移动方向作用：转动关节不承受重力矩。
    parameters:
      l1: {description: 连杆 1 的长度}
      l2: {description: 连杆 2 的长度}
      l3: {description: 立柱长度}
      m1: {description: 连杆 1 的质量}
      m2: {description: 连杆 2 的质量}
      m3: {description: 立柱质量}
      g: {description: 重力加速度}
