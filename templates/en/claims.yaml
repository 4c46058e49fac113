# What the claims judge writes (results.json's `diagnosis` and `reason` of each claim), in English.
# templates/zh/claims.yaml has the same keys in Chinese.  Each message is text with named
# placeholders, {entry}, which the judge fills in (with numbers, LaTeX, or other messages, put in
# words first); {{ and }} are literal braces.  A message may use all of its arguments or some.
# See templates/README.md, "The judge's words".

separators:
  clauses: "; "     # between the slips of one diagnosis, and the notes of a reason
  items: ", "       # between the equations of a list

messages:
  # what each quantity of a value claim is
  quantity:
    qdd: "q̈ of the cost"
    tau: "τ of the cost"
    lambda: "the multiplier λ of J q̈ = p̈ − J̇q̇"
    cost: "the cost's value"
    M_general: "M(q)"
    g_general: "G(q)"
    C_general: "C(q, q̇)"
    J_general: "J(q)"
    p_general: "p(q)"
    Jdot_qd_general: "J̇(q, q̇) q̇"
    tau_of_qdd: "τ = M q̈ + C q̇ + g at the state, q̈ symbolic"
    M: "M at the state"
    g: "g at the state"
    C: "C at the state"
    h: "C q̇ + g at the state"
    J: "J at the state"
    p: "p at the state"
    Jdot_qd: "J̇ q̇ at the state"

  # an entry of a matrix (k, i, j count from 1)
  entry:
    vector: "entry {k}"
    matrix: "entry ({i}, {j})"

  # values, compared with the computation at random points, then exactly
  value:
    equals: "equals the computed {what}{convention}, {how}"
    convention: " in the submission's convention (a Lagrangian without ½: {k} × the report's)"
    convention_diagnosis: "in the submission's convention (a Lagrangian without ½: {k} × the report's)"
    exactly: "exactly and at {draws} random points"
    numerically: "at {draws} random points (the exact check was inconclusive)"
    depends_on: "depends on {names}, which the value does not"
    does_not_depend: "{what} does not depend on {names}"
    differs: "differs from the computed {what}: {diagnosis}"
    # a numeric answer, compared at the parameter values within a tolerance
    numeric_equals: "agrees with the computed {what}{convention}{at} to {tolerance} in every entry"
    numeric_differs: "is not the computed {what}{at} to {tolerance}: {diagnosis}"
    compared_values: " at the parameter values {values}"
    compared_random: " at {draws} random values of {names}"
    compared_both: " at {values} and {draws} random values of {names}"
    parameter: "${name} = {value}$"
    needs_values: "a number, but {names} has no value in the assignment"
    no_values: "{what} depends on {names}, which the assignment leaves without a value: a number cannot be compared with it"
    # what differs (diagnosis.py): the whole matrix, or entry by entry
    transposed: "transposed"
    swapped: "{first} and {second} swapped"
    slip: "{slip}"
    other_values: "computed at {found} instead of {given}"
    only_exactly: "differs only in the exact check"
    every_entry: "{slip} in every entry"
    entries: "{slips}"
    entry_is_zero: "{entry} is 0"
    entry_factor: "{slip} in {entry}"
    slip_in: "{slip} in {entry}"
    entry_differs: "{entry} differs"
    term_missing: "the term ${term}$ missing in {entry}"
    term_extra: "an extra term ${term}$ in {entry}"
    term_coefficient: "the term ${term}$ written as ${written}$ in {entry}"
    term_sign: "the term ${term}$ with the wrong sign in {entry}"
    rounded: "{entry} rounded to {digits} significant figures: ${written}$ for ${value}$"
    sign: "a sign"
    factor: "a missing factor ${factor}$"
    shape_entries: "{expected} entries expected, {given} given"
    shape_matrix: "a ${expected}$ matrix expected, ${given}$ given"
    unit: "the unit {written} is not that of {what} (${expected}$)"

  # how close a numeric answer must come
  tolerance:
    sigfigs: "{n} significant figures"
    rtol: "a relative error of ${rtol}$"
    default: "{tolerance} (the default)"

  # common slips: a value computed with a term left out or counted twice
  slip:
    base_values: "computed with the base assignment's values, not the variant's"
    missing_gravity: "the gravity torque $G(q)$ left out"
    gravity_twice: "the gravity torque $G(q)$ counted twice"
    missing_velocity: "the velocity torque $C(q, \\dot{{q}})\\,\\dot{{q}}$ left out"
    missing_drift: "the drift $\\dot{{J}}\\dot{{q}}$ left out of $J\\ddot{{q}} = \\ddot{{p}} - \\dot{{J}}\\dot{{q}}$"
    missing_gravity_in_cost: "the gravity torque $G(q)$ left out of $\\tau$ in the cost"

  # cost definitions, evaluated on the assignment's quantities
  definition:
    shapes_do_not_fit: "the shapes do not fit: {error}"
    cannot_evaluate: "the cost cannot be evaluated for matrices of the context's shapes"
    not_scalar: "not a scalar: a {size} matrix"
    a_number: "a cost is a number"
    with_half: "with the ½, as the assignment defines it"
    equals: "equals the assignment's cost ½ xᵀWx ({cost}) at {draws} random q̈"
    without_half: "without the ½: twice the assignment's cost"
    twice: >-
      twice the assignment's cost ½ xᵀWx ({cost}) at {draws} random q̈: written without the ½,
      which does not move the minimiser
    factor: "a factor ${factor}$: not the assignment's cost"
    times: "${factor}$ times the assignment's cost ({cost})"
    other: "not the assignment's cost"
    not_proportional: "not proportional to the assignment's cost ½ xᵀWx ({cost})"

  # formulas of the method, evaluated with random matrices
  formula:
    identity: "an identity: holds for {draws} random draws of {names}{notes}"
    at_optimum: "holds{at} ({draws} random draws of {names}); not an identity{notes}"
    does_not_hold: "does not hold{where}: {diagnosis}{notes}"
    for_random: " for random {names}"
    at_stationary_point: " at the stationary point of the submission's own Lagrangian
      ${lagrangian}$ (`{id}`), ∂/∂q̈ = 0 and ∂/∂λ = 0 solved numerically for each draw"
    at_method_stationary_point: " at the stationary point of the method's Lagrangian
      $\\tfrac{{1}}{{2}}\\ddot{{q}}^{{\\top}} W \\ddot{{q}} + \\lambda^{{\\top}}(\\ddot{{p}} - J\\ddot{{q}})$ (the
      submission defines none; its λ is the answer key's), solved for each draw"
    sides_have_shapes: "the sides have shapes {left} and {right}"
    cannot_be_equal: "the two sides cannot be equal"
    shapes_do_not_fit: "the shapes do not fit: {error}"
    cannot_evaluate: "the formula cannot be evaluated for matrices of the context's shapes"
    transpose_repairs: "the shapes do not fit ({error}); with ${repaired}$ the formula holds{holds}"
    identically: " identically"
    # the notes that close a reason: what was not drawn at random
    notes: " ({notes})"
    kinematic: "p, J of the assignment's arm at random q; ṗ, p̈ the time derivatives of p(q(t))"
    torque_law: "τ = M q̈ + C q̇ + g, the equations of motion"
    given: "given {equations}"
    equation: "${equation}$"
    # a formula that defines a 1x1 symbol: an objective, a Lagrangian
    defines: "defines {name}"
    defines_as: "defines {name} as {what}{hessian} ({draws} random draws)"
    a_lagrangian: "a Lagrangian: objective + λᵀ(p̈ − Jq̈)"
    an_objective: "an objective: a strictly convex quadratic in q̈"
    hessian_2w: "; its Hessian is 2W: the report's ½ q̈ᵀWq̈ times 2 (no ½), the same minimiser"
    hessian_w: "; its Hessian is W: the report's ½ q̈ᵀWq̈"
    not_linear_in_lambda: "not linear in λ"
    lagrangian_adds: "a Lagrangian adds λᵀ(constraint) to the objective"
    not_the_multiplier_term: "the multiplier term is not λᵀ(p̈ − Jq̈)"
    the_constraint: "the constraint of the method is J q̈ = p̈ (at rest)"
    not_quadratic: "not quadratic in q̈"
    needs_quadratic: "the method needs a quadratic cost"
    not_strictly_convex: "not strictly convex in q̈: no unique minimiser"
    hessian_not_positive: "the Hessian in q̈ is not positive definite"

  # what is wrong with a formula (diagnosis.py): the first repair that makes it hold
  repair:
    sides_ratio: "{slip}: the left side is ${ratio}$ times the right"
    sign: "a sign"
    factor: "a factor ${factor}$"
    inverse_too_many: "an inverse too many: ${written}$ should be ${right}$"
    missing_inverse: "a missing inverse: ${written}$ should be ${right}$"
    transpose_too_many: "a transpose too many: ${written}$ should be ${right}$"
    missing_transpose: "a missing transpose: ${written}$ should be ${right}$"
    sides_differ: "the two sides differ"

  # a claim this tool cannot read ({error}: the parser's message)
  unparsed:
    diagnosis: "{error}"
    reason: "the tool could not read this claim (not the student's error): {error}"

  # a claim past the judge's bounds ({why}: too_large.time or too_large.overflow)
  too_large:
    diagnosis: "too large to judge: {why}"
    reason: "the tool could not judge this claim within its bounds (not the student's error): {why}"
    time: "not judged within {seconds} s"
    overflow: "its value leaves a double's range at the random draws"

  # a statement, graded by the answer key (the rubric's accepted answers) or by a person
  statement:
    accepted: "one of the answer key's accepted answers"
    not_accepted: "not one of the answer key's accepted answers ({accepted})"
    by_hand: "graded by a person (overrides.yaml); the answer key accepts no answer of its own"

  # the grade sheet's words
  grade:
    missing: "not answered"
