# 论断评判（claims）所用的中文措辞：results.json 中每条论断的 `diagnosis_zh` 与 `reason_zh`。
# The judge's words in Chinese: the keys of templates/en/claims.yaml, each message text with named
# placeholders, {entry}, which the judge fills in; {{ and }} are literal braces.  Typography: a
# space wherever Chinese meets Latin or Greek letters and digits, also next to what the
# placeholders bring in.  See templates/README.md, "The judge's words".

typography:
  space_between_han_and_latin: true

separators:
  clauses: "；"
  items: "，"

messages:
  quantity:
    qdd: "该代价下的 q̈"
    tau: "该代价下的 τ"
    lambda: "约束 J q̈ = p̈ − J̇q̇ 的乘子 λ"
    cost: "代价值"
    M_general: "M(q)"
    g_general: "G(q)"
    C_general: "C(q, q̇)"
    J_general: "J(q)"
    p_general: "p(q)"
    Jdot_qd_general: "J̇(q, q̇) q̇"
    tau_of_qdd: "该状态下的 τ = M q̈ + C q̇ + g（q̈ 为符号）"
    M: "该状态下的 M"
    g: "该状态下的 g"
    C: "该状态下的 C"
    h: "该状态下的 C q̇ + g"
    J: "该状态下的 J"
    p: "该状态下的 p"
    Jdot_qd: "该状态下的 J̇ q̇"

  entry:
    vector: "第 {k} 个分量"
    matrix: "第 ({i}, {j}) 个元素"

  value:
    equals: "等于计算所得的{what}{convention}，{how}"
    convention: "（按原稿的约定：拉格朗日函数不带 ½，是本报告的 {k} 倍）"
    convention_diagnosis: "按原稿的约定：拉格朗日函数不带 ½，是本报告的 {k} 倍"
    exactly: "精确成立，并在 {draws} 个随机点上成立"
    numerically: "在 {draws} 个随机点上成立（精确判定未得出结论）"
    depends_on: "含有 {names}，而该量与之无关"
    does_not_depend: "{what}与 {names} 无关"
    differs: "与计算所得的{what}不同：{diagnosis}"
    numeric_equals: "{at}与计算所得的{what}{convention}在 {tolerance} 内逐项一致"
    numeric_differs: "{at}与计算所得的{what}在 {tolerance} 内不一致：{diagnosis}"
    compared_values: "在参数取值 {values} 处"
    compared_random: "在 {names} 的 {draws} 组随机取值处"
    compared_both: "在 {values} 及 {names} 的 {draws} 组随机取值处"
    parameter: "${name} = {value}$"
    needs_values: "给出的是数值，但题中 {names} 没有取值"
    no_values: "{what}含有 {names}，而题中没有给出其取值：无法与数值比较"
    transposed: "写成了转置"
    swapped: "{first}与{second}互换了"
    slip: "{slip}"
    other_values: "是在 {found} 而非 {given} 时算出的"
    only_exactly: "仅在精确判定中不同"
    every_entry: "每个分量都{slip}"
    entries: "{slips}"
    entry_is_zero: "{entry}为 0"
    entry_factor: "{entry}{slip}"
    slip_in: "{entry}{slip}"
    entry_differs: "{entry}不同"
    term_missing: "{entry}缺少项 ${term}$"
    term_extra: "{entry}多了项 ${term}$"
    term_coefficient: "{entry}中项 ${term}$ 写成了 ${written}$"
    term_sign: "{entry}中项 ${term}$ 的符号相反"
    rounded: "{entry}只保留了 {digits} 位有效数字：${written}$，应为 ${value}$"
    sign: "符号相反"
    factor: "缺少因子 ${factor}$"
    shape_entries: "应有 {expected} 个分量，给出 {given} 个"
    shape_matrix: "应为 ${expected}$ 矩阵，给出的是 ${given}$"
    unit: "单位 {written} 不是{what}的单位（${expected}$）"

  tolerance:
    sigfigs: "{n} 位有效数字"
    rtol: "相对误差 ${rtol}$"
    default: "{tolerance}（默认）"

  slip:
    base_values: "用的是原作业的数值，而不是本变体的数值"
    missing_gravity: "漏掉了重力矩 $G(q)$"
    gravity_twice: "重力矩 $G(q)$ 算了两次"
    missing_velocity: "漏掉了速度项 $C(q, \\dot{{q}})\\,\\dot{{q}}$"
    missing_drift: "在 $J\\ddot{{q}} = \\ddot{{p}} - \\dot{{J}}\\dot{{q}}$ 中漏掉了漂移项 $\\dot{{J}}\\dot{{q}}$"
    missing_gravity_in_cost: "代价中的 $\\tau$ 漏掉了重力矩 $G(q)$"

  definition:
    shapes_do_not_fit: "矩阵形状不匹配：{error}"
    cannot_evaluate: "按上下文给定的矩阵形状无法计算该代价"
    not_scalar: "不是标量，而是 {size} 矩阵"
    a_number: "代价应当是一个数"
    with_half: "带 ½，与本题的定义一致"
    equals: "在 {draws} 个随机 q̈ 处等于本题的代价 ½ xᵀWx（{cost}）"
    without_half: "不带 ½：是本题代价的两倍"
    twice: "在 {draws} 个随机 q̈ 处是本题代价 ½ xᵀWx（{cost}）的两倍：少写了 ½，不影响极小点"
    factor: "相差因子 ${factor}$：不是本题的代价"
    times: "是本题代价（{cost}）的 ${factor}$ 倍"
    other: "不是本题的代价"
    not_proportional: "与本题的代价 ½ xᵀWx（{cost}）不成比例"

  formula:
    identity: "恒等式：对 {names} 的 {draws} 次随机取值都成立{notes}"
    at_optimum: "{at}成立（{names} 的 {draws} 次随机取值）；不是恒等式{notes}"
    does_not_hold: "{where}不成立：{diagnosis}{notes}"
    for_random: "在 {names} 随机取值时"
    at_stationary_point: >-
      在原稿自己的拉格朗日函数 ${lagrangian}$（`{id}`）的驻点处（每次取值都数值求解 ∂/∂q̈ = 0 与 ∂/∂λ = 0）
    at_method_stationary_point: >-
      在本方法的拉格朗日函数 $\tfrac{{1}}{{2}}\ddot{{q}}^{{\top}} W \ddot{{q}} + \lambda^{{\top}}(\ddot{{p}} - J\ddot{{q}})$
      的驻点处（原稿没有给出自己的拉格朗日函数；其 λ 即答案的 λ；每次取值都求解驻点）
    sides_have_shapes: "两边的形状分别是 {left} 和 {right}"
    cannot_be_equal: "两边不可能相等"
    shapes_do_not_fit: "矩阵形状不匹配：{error}"
    cannot_evaluate: "按上下文给定的矩阵形状无法计算该公式"
    transpose_repairs: "形状不匹配（{error}）；改为 ${repaired}$ 后，公式{holds}成立"
    identically: "恒"
    notes: "（{notes}）"
    kinematic: "p、J 取本题机械臂在随机 q 处的值；ṗ、p̈ 为 p(q(t)) 的时间导数"
    torque_law: "τ = M q̈ + C q̇ + g 为动力学方程"
    given: "已知 {equations}"
    equation: "${equation}$"
    defines: "定义 {name}"
    defines_as: "定义 {name} 为{what}{hessian}（{draws} 次随机取值）"
    a_lagrangian: "拉格朗日函数：目标函数 + λᵀ(p̈ − Jq̈)"
    an_objective: "目标函数：关于 q̈ 严格凸的二次函数"
    hessian_2w: "；其 Hessian 为 2W：是本报告 ½ q̈ᵀWq̈ 的两倍（不带 ½），极小点相同"
    hessian_w: "；其 Hessian 为 W：即本报告的 ½ q̈ᵀWq̈"
    not_linear_in_lambda: "关于 λ 不是线性的"
    lagrangian_adds: "拉格朗日函数是在目标函数上加 λᵀ（约束）"
    not_the_multiplier_term: "乘子项不是 λᵀ(p̈ − Jq̈)"
    the_constraint: "该方法的约束是 J q̈ = p̈（静止时）"
    not_quadratic: "关于 q̈ 不是二次的"
    needs_quadratic: "该方法需要二次代价"
    not_strictly_convex: "关于 q̈ 不是严格凸的：极小点不唯一"
    hessian_not_positive: "关于 q̈ 的 Hessian 矩阵不是正定的"

  repair:
    sides_ratio: "{slip}：左边是右边的 ${ratio}$ 倍"
    sign: "符号相反"
    factor: "相差因子 ${factor}$"
    inverse_too_many: "多了一个逆：${written}$ 应为 ${right}$"
    missing_inverse: "缺少一个逆：${written}$ 应为 ${right}$"
    transpose_too_many: "多了一个转置：${written}$ 应为 ${right}$"
    missing_transpose: "缺少一个转置：${written}$ 应为 ${right}$"
    sides_differ: "两边不相等"

  unparsed:
    diagnosis: "本工具无法读取：{error}"
    reason: "本工具无法读取这一项（这不是原稿的错误）：{error}"

  too_large:
    diagnosis: "过大，无法判定：{why}"
    reason: "本工具无法在其限度内判定这一项（这不是原稿的错误）：{why}"
    time: "未能在 {seconds} 秒内判定"
    overflow: "其数值在随机取值处超出双精度浮点数的范围"

  statement:
    accepted: "属于答案要点认可的答案"
    not_accepted: "不属于答案要点认可的答案（{accepted}）"
    by_hand: "由人工评分（overrides.yaml）；答案要点本身不认可任何答案"

  grade:
    missing: "未作答"
