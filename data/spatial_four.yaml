# Four joints in space, the third prismatic, as a modified DH table (Craig): a point task, so
# the arm is redundant by one. Every number given.
name: spatial_four
title: A four-joint spatial arm with a slide
description: >-
  A vertical waist, a horizontal shoulder, a telescoping upper arm and a wrist joint carry a short
  tool. The tool point must accelerate forward and down while every joint moves. Three coordinates
  of a point and four joints: the arm is redundant by one, and the costs choose among its motions.
parameters:
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
robot:
  dh: modified
  gravity: [0, 0, -g]
  tool: [1/4, 0, 0]
  joints:
    - {type: revolute, d: 1/2, mass: 2, com: [0, 0, -1/4], inertia: {rod: 1/2, axis: z}}
    - {type: revolute, alpha: pi/2, mass: 3/2, com: [1/4, 0, 0], inertia: {rod: 1/2}}
    - {type: prismatic, a: 1/2, alpha: -pi/2, theta: pi/2, mass: 1, com: [0, 0, -1/8], inertia: {box: [1/10, 1/10, 1/4]}}
    - {type: revolute, alpha: pi/2, mass: 1/2, com: [1/8, 0, 0], inertia: [[1/100, 0, 0], [0, 1/50, 1/200], [0, 1/200, 1/50]]}
state:
  q: [pi/6, pi/4, 1/3, -pi/3]
  qd: [1/2, -1, 1/4, 1]
task:
  pdd: [1/2, 0, -1]
# A whole motion: the tool point goes on 15 cm along the line it already moves on, in 2 s.
trajectory:
  path: {kind: line, length: 0.15}
  duration: 2
  dt: 0.01
editions:
  zh:
    title: 带移动关节的四关节空间机械臂
    description: >-
      竖直的腰关节、水平的肩关节、可伸缩的上臂和一个腕关节带动一段短工具。各关节都在运动，工具点需向前、向下加速。
      空间中一点的三个坐标对应四个关节：机械臂冗余度为一，由代价函数在其运动中作出选择。
    parameters:
      g: {description: 重力加速度}
