# A speed sweep at 5000 N and 30 µm (the operating points of the paper's Fig. 12): 10, 20, 30 and
# 40 rpm, each held long enough for Poincaré sections from the measured acceleration.
name: paper-speed-sweep
interference_um: 30
sensors: [dh5980_x, dh5980_y, thermo_body]
steps:
  - {name: run-up, thrust_n: 0, speed_rpm: 10, duration_s: 5}
  - {name: load-5000N-10rpm, thrust_n: 5000, speed_rpm: 10, duration_s: 120}
  - {name: load-5000N-20rpm, thrust_n: 5000, speed_rpm: 20, duration_s: 90}
  - {name: load-5000N-30rpm, thrust_n: 5000, speed_rpm: 30, duration_s: 90}
  - {name: load-5000N-40rpm, thrust_n: 5000, speed_rpm: 40, duration_s: 90}
  - {name: unload, thrust_n: 0, speed_rpm: 0, duration_s: 10}
