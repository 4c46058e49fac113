# A seven-joint arm read from a URDF file (data/seven.urdf: dimensions and inertias of the
# order of a collaborative arm's, every number given): a point task, redundant by four.
name: seven
title: A seven-joint arm from a URDF file
description: >-
  Seven revolute joints, alternately about the upper arm's axis and across it, as in the
  collaborative arms of today, read from a URDF file. The tool point, 0.107 m beyond the flange,
  must accelerate forward and down while three joints turn. A point in space has three
  coordinates: the arm is redundant by four.
parameters:
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
robot:
  urdf: seven.urdf
  gravity: [0, 0, -g]
  tool: [0, 0, 107/1000]
state:
  q: [0, -pi/4, 0, -3*pi/4, 0, pi/2, pi/4]
  qd: [1/10, 0, -1/10, 0, 1/5, 0, 0]
task:
  pdd: [1/2, 0, -1/4]
editions:
  zh:
    title: 由 URDF 文件给出的七关节机械臂
    description: >-
      七个转动关节，轴线交替沿上臂方向和与之垂直的方向，与当今的协作机械臂相同，由 URDF 文件读入。
      工具点位于法兰外 0.107 m 处；三个关节转动时，工具点需向前、向下加速。空间中一点有三个坐标：机械臂冗余度为四。
    parameters:
      g: {description: 重力加速度}
