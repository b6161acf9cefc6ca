# A goal that cannot be reached: a row of modules stored across the whole truss walls the
# right half off. Every node whose robot envelope would touch a module is colliding, so
# A* finds no path; `oisi-verif crawl` prints `reached: false` with the reason (exit 1).
name: crawl-walled
crawl:
  truss: {nx: 24, ny: 16, pitch_m: 0.5}
  obstacles:
    - {name: module-1, a_m: 0.6, b_m: 1.6, eps: 0.4, x_m: 6.0, y_m: 1.2}
    - {name: module-2, a_m: 0.6, b_m: 1.6, eps: 0.4, x_m: 6.0, y_m: 3.8}
    - {name: module-3, a_m: 0.6, b_m: 1.6, eps: 0.4, x_m: 6.0, y_m: 6.4}
  start: [2, 7]
  goal: [21, 8]
