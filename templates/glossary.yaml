# The report's terms, one translation each: both editions' templates read them (the context's
# `glossary`), and so do the figures (their legends and axis labels). A term that two templates
# would otherwise translate differently is written here once; `avoid` lists the variants that the
# zh report must not use (tests/test_glossary.py checks the rendered reports).
#
#   <section>:
#     <key>: {en: ..., zh: ..., avoid: [...]}     # avoid: zh variants of the same term
#
# Words only, with inline math $...$ where a term holds a symbol: every value is text for
# derivations.report.markup.text.

terms:
  inertia_matrix: {en: inertia matrix, zh: 惯性矩阵, avoid: [惯量矩阵]}
  moment_of_inertia: {en: moment of inertia, zh: 转动惯量}
  inertia_weighted: {en: inertia-weighted, zh: 惯性加权, avoid: [惯量加权]}
  acceleration_energy: {en: acceleration energy, zh: 加速度能, avoid: [加速度能量]}
  coriolis_matrix: {en: Coriolis and centrifugal matrix, zh: 科氏力与离心力矩阵}
  gravity_torques: {en: gravity torques, zh: 重力矩, avoid: [重力项]}
  jacobian: {en: Jacobian, zh: 雅可比矩阵}
  drift: {en: drift, zh: 漂移项}
  end_effector: {en: end effector, zh: 末端执行器}
  view_front: {en: "front (x–z)", zh: "主视图 (x–z)"}
  view_side: {en: "side (y–z)", zh: "侧视图 (y–z)"}
  view_top: {en: "top (x–y)", zh: "俯视图 (x–y)"}
  view_iso: {en: isometric, zh: 等轴测图}
  centre_of_mass: {en: centre of mass, zh: 质心}
  joint: {en: joint, zh: 关节}
  multiplier: {en: Lagrange multiplier, zh: 拉格朗日乘子}
  dynamically_consistent: {en: dynamically consistent, zh: 动力学一致}
  null_space: {en: null space, zh: 零空间}
  pseudoinverse: {en: pseudoinverse, zh: 伪逆}
  weight: {en: weight, zh: 权重}
  method: {en: Method, zh: 求解方法}
  notation: {en: Notation, zh: 符号说明}
  submission: {en: submission, zh: 原稿}

# What each kind of cost minimises, in words: section headings, table rows, figure legends.
costs:
  joint: {en: joint accelerations, zh: 关节加速度}
  absolute: {en: absolute link accelerations, zh: 绝对角加速度}
  inertia: {en: inertia-weighted accelerations, zh: 惯性加权加速度, avoid: [惯量加权加速度]}
  torque: {en: joint torques, zh: 关节力矩}
  weight: {en: weighted joint accelerations, zh: 加权关节加速度}
  torque_weight: {en: weighted joint torques, zh: 加权关节力矩}

# The kinds of slip a claims file names (`slip.kind`, derivations.spec.claims.SLIP_KINDS).
slips:
  arithmetic: {en: an arithmetic error, zh: 计算错误}
  lost_denominator: {en: a denominator lost in the export, zh: 导出时丢失了分母}
  missing_inverse: {en: a missing inverse, zh: 漏写了矩阵的逆}
  wrong_variable: {en: a derivative with respect to the wrong variable, zh: 对错误的变量求导}
  wrong_quantity: {en: "a velocity where an acceleration is meant", zh: 把加速度说成了速度}
  wording: {en: a slip of wording, zh: 措辞不当}
  interpretation: {en: a wrong physical interpretation, zh: 物理意义理解有误}

# The steps of a derivation a slip enters at (`slip.step`); {row} is the row of a vector.
steps:
  kinematics: {en: "the kinematics: $p$ is the end-effector position", zh: 运动学：$p$ 为末端执行器位置}
  definition: {en: the definition of the cost, zh: 代价函数的定义}
  weight: {en: the weight $W$, zh: 权重 $W$}
  expansion: {en: "the expansion of the torque cost, $Q = M^{\\top} W_{\\tau} M$", zh: "力矩代价的展开式 $Q = M^{\\top} W_{\\tau} M$"}
  stationarity: {en: "the stationarity conditions", zh: 极值条件}
  lambda: {en: "the multiplier $\\lambda$", zh: "乘子 $\\lambda$"}
  qdd: {en: "the accelerations $\\ddot{q}$", zh: "加速度 $\\ddot{q}$"}
  tau: {en: "the torques $\\tau = M \\ddot{q} + h$", zh: "力矩 $\\tau = M \\ddot{q} + h$"}
  tau_row: {en: "row {row} of the torques $\\tau = M \\ddot{q} + h$", zh: "力矩 $\\tau = M \\ddot{q} + h$ 的第 {row} 行"}

# Words in the figures: their legends, axis labels and notes (the en words are those the English
# figures have always shown). A figure's text is either words or matplotlib mathtext, never both
# in one label: mathtext draws its plain words in the math font, which has no Chinese.
# {names}: the parameters without values.
figures:
  joint: {en: joint, zh: 关节}
  centre_of_mass: {en: centre of mass, zh: 质心}
  end_effector: {en: end effector, zh: 末端执行器}
  view_front: {en: "front (x–z)", zh: "主视图 (x–z)"}
  view_side: {en: "side (y–z)", zh: "侧视图 (y–z)"}
  view_top: {en: "top (x–y)", zh: "俯视图 (x–y)"}
  view_iso: {en: isometric, zh: 等轴测图}
  time: {en: t (s), zh: 时间 t (s)}
  stopped: {en: stopped, zh: 停止}
  unresolved: {en: "below the integration's accuracy", zh: 低于积分精度}
  needs_values: {en: "this figure needs numeric values for {names}", zh: "此图需要以下参数的数值：{names}"}
