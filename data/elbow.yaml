# The spatial RRR elbow of the textbooks (Spong, Hutchinson & Vidyasagar, ex. 3.2): a standard
# DH table in symbols, the task a point in space. Not redundant: every cost finds q̈ = J⁻¹b.
name: elbow
title: The spatial elbow arm (RRR)
description: >-
  A waist, a shoulder and an elbow: three revolute joints, the first vertical, the other two
  parallel and horizontal, each link a slender rod. The tool point at the end of the forearm must
  accelerate forward and down while the arm moves. With three joints for the three coordinates of
  a point in space, the arm is not redundant, and every cost must find the same accelerations.
parameters:
  l1: {value: 0.4, unit: m, description: height of the shoulder (length of link 1)}
  l2: {value: 0.35, unit: m, description: length of the upper arm}
  l3: {value: 0.3, unit: m, description: length of the forearm}
  m1: {value: 3, unit: kg, description: mass of link 1}
  m2: {value: 2, unit: kg, description: mass of the upper arm}
  m3: {value: 1.5, unit: kg, description: mass of the forearm}
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
robot:
  dh: standard
  gravity: [0, 0, -g]
  joints:
    - {type: revolute, d: l1, alpha: pi/2, mass: m1, com: [0, -l1/2, 0], inertia: {rod: l1, axis: y}}
    - {type: revolute, a: l2, mass: m2, com: [-l2/2, 0, 0], inertia: {rod: l2}}
    - {type: revolute, a: l3, mass: m3, com: [-l3/2, 0, 0], inertia: {rod: l3}}
state:
  q: [pi/6, pi/4, -pi/2]
  qd: [1/2, -1, 1/4]
task:
  pdd: [1, 0, -1/2]
editions:
  zh:
    title: 空间肘型机械臂（RRR）
    description: >-
      腰、肩、肘三个转动关节：第一个关节轴竖直，后两个关节轴平行且水平，各连杆均为细长杆。机械臂运动中，
      前臂末端的工具点需向前、向下加速。三个关节对应空间中一点的三个坐标，机械臂没有冗余，各代价函数必须得到相同的关节加速度。
    parameters:
      l1: {description: 肩高（连杆 1 的长度）}
      l2: {description: 上臂长度}
      l3: {description: 前臂长度}
      m1: {description: 连杆 1 的质量}
      m2: {description: 上臂质量}
      m3: {description: 前臂质量}
      g: {description: 重力加速度}
