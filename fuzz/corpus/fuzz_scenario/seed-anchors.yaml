name: &n anchored
description: *n
gates:
  - &g {metric: ate, max: 1}
  - *g
