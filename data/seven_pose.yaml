# The seven-joint arm of seven.urdf with a task of six rows: the tool point's acceleration and
# the last frame's angular acceleration, so that the arm is redundant by one (task.rows).
name: seven_pose
title: A seven-joint arm with a task of position and orientation
description: >-
  The seven-joint arm of the URDF file, at the same pose and moving as before, must now give its
  tool frame a whole acceleration: the tool point accelerates forward and down while the frame
  turns faster about the vertical. Six task rows and seven joints: the arm is redundant by one.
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
  rows: [x, y, z, wx, wy, wz]
  pdd: [1/2, 0, -1/4, 0, 0, 1/2]
editions:
  zh:
    title: 同时规定位置与姿态的七关节机械臂
    description: >-
      URDF 文件给出的七关节机械臂处于与前例相同的位姿和运动状态，现在要求其工具坐标系获得完整的加速度：工具点向前、向下加速，
      同时坐标系绕竖直轴的转动加快。任务有六行而关节有七个：机械臂冗余度为一。
    parameters:
      g: {description: 重力加速度}
